#include "framework/io/csv_table.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace hpsim {

bool CsvReader::next(CsvRow& row) {
  std::string line;
  if (!std::getline(in_, line)) return false;
  row.line = ++line_;
  row.text.clear();
  row.fields.assign(1, std::string());
  bool quoted = false;
  for (;;) {
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      std::string& field = row.fields.back();
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          field += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        row.fields.emplace_back();
      } else if (c != '\r') {
        field += c;
      }
    }
    row.text += line;
    // A quoted field goes on past the line break; at the end of the input it ends there.
    if (!quoted || !std::getline(in_, line)) break;
    ++line_;
    row.fields.back() += '\n';
    row.text += '\n';
  }
  if (!row.text.empty() && row.text.back() == '\r') row.text.pop_back();
  return true;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::optional<double> csv_number(const std::string& field) {
  double value = 0.0;
  const char* begin = field.data();
  const char* end = begin + field.size();
  const auto [rest, error] = std::from_chars(begin, end, value);
  if (error == std::errc() && rest == end) return value;
  if (field == "nan" || field == "-nan") return std::numeric_limits<double>::quiet_NaN();
  return std::nullopt;
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return columns[i];
  }
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  throw std::runtime_error(fmt::format("no column '{}' (columns: {})", name, known));
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open '{}'", path));
  CsvReader reader(in);
  CsvRow row;
  if (!reader.next(row)) throw std::runtime_error(fmt::format("{}: empty file", path));
  CsvTable table;
  table.names = row.fields;
  table.columns.resize(table.names.size());
  while (reader.next(row)) {
    if (row.text.empty()) continue;
    if (row.fields.size() != table.names.size()) {
      throw std::runtime_error(fmt::format("{}:{}: {} fields, expected {}", path, row.line,
                                           row.fields.size(), table.names.size()));
    }
    for (std::size_t i = 0; i < row.fields.size(); ++i) {
      const std::optional<double> value = csv_number(row.fields[i]);
      if (!value) {
        throw std::runtime_error(
            fmt::format("{}:{}: '{}' is not a number", path, row.line, row.fields[i]));
      }
      table.columns[i].push_back(*value);
    }
  }
  return table;
}

}  // namespace hpsim
