#include "framework/recorder.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hpsim {

namespace {
std::string temporary_name(const std::string& path) {
  return fmt::format("{}.tmp-{}", path, static_cast<long>(::getpid()));
}

// CSV-quotes a field that needs it.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

[[noreturn]] void io_failure(const std::string& what, const std::string& path) {
  throw std::runtime_error(fmt::format("{} '{}': {}", what, path, std::strerror(errno)));
}
}  // namespace

std::string CsvRecorder::units_path(const std::string& csv_path) {
  const std::string suffix = ".csv";
  if (csv_path.size() > suffix.size() &&
      csv_path.compare(csv_path.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return csv_path.substr(0, csv_path.size() - suffix.size()) + ".units.csv";
  }
  return csv_path + ".units.csv";
}

CsvRecorder::CsvRecorder(const std::string& path, const std::vector<Output>& outputs)
    : path_(path),
      temporary_(temporary_name(path)),
      units_temporary_(temporary_name(units_path(path))) {
  std::FILE* units = std::fopen(units_temporary_.c_str(), "w");
  if (units == nullptr) io_failure("cannot write", units_path(path));
  std::fputs("name,unit\ntime,s\n", units);
  for (const Output& output : outputs) {
    std::fprintf(units, "%s,%s\n", csv_field(output.name).c_str(), csv_field(output.unit).c_str());
  }
  if (std::fclose(units) != 0) io_failure("cannot write", units_path(path));

  file_ = std::fopen(temporary_.c_str(), "w");
  if (file_ == nullptr) {
    std::remove(units_temporary_.c_str());
    io_failure("cannot write", path);
  }
  std::string header = "time";
  for (const Output& output : outputs) {
    header += ',';
    header += csv_field(output.name);
  }
  header += "\n";
  std::fputs(header.c_str(), file_);
}

CsvRecorder::~CsvRecorder() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_) {
    std::remove(temporary_.c_str());
    std::remove(units_temporary_.c_str());
  }
}

void CsvRecorder::record(double t, std::span<const double> values) {
  fmt::memory_buffer line;
  fmt::format_to(std::back_inserter(line), "{:.12g}", t);
  for (double value : values) fmt::format_to(std::back_inserter(line), ",{:.12g}", value);
  line.push_back('\n');
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size())
    io_failure("cannot write", path_);
  ++rows_;
}

void CsvRecorder::commit() {
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    io_failure("cannot write", path_);
  }
  file_ = nullptr;
  if (std::rename(units_temporary_.c_str(), units_path(path_).c_str()) != 0) {
    io_failure("cannot create", units_path(path_));
  }
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) io_failure("cannot create", path_);
  committed_ = true;
}

std::vector<double> MemoryRecorder::column(std::size_t index) const {
  std::vector<double> values;
  values.reserve(rows.size());
  for (const auto& row : rows) values.push_back(row.at(index));
  return values;
}

}  // namespace hpsim
