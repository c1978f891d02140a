#include "framework/io/csv_table.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hpsim {

namespace {
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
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
      fields.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}
}  // namespace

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
  CsvTable table;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(fmt::format("{}: empty file", path));
  table.names = split_fields(line);
  table.columns.resize(table.names.size());
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() != table.names.size()) {
      throw std::runtime_error(fmt::format("{}:{}: {} fields, expected {}", path, line_number,
                                           fields.size(), table.names.size()));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      double value = 0.0;
      const char* begin = fields[i].data();
      const char* end = begin + fields[i].size();
      const auto [rest, error] = std::from_chars(begin, end, value);
      if (error != std::errc() || rest != end) {
        if (fields[i] == "nan" || fields[i] == "-nan") {
          value = std::numeric_limits<double>::quiet_NaN();
        } else {
          throw std::runtime_error(
              fmt::format("{}:{}: '{}' is not a number", path, line_number, fields[i]));
        }
      }
      table.columns[i].push_back(value);
    }
  }
  return table;
}

}  // namespace hpsim
