#include "framework/io/recorder.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include "framework/io/csv_table.hpp"

namespace hpsim {

std::string CsvRecorder::units_path(const std::string& csv_path) {
  const std::string suffix = ".csv";
  if (csv_path.size() > suffix.size() &&
      csv_path.compare(csv_path.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return csv_path.substr(0, csv_path.size() - suffix.size()) + ".units.csv";
  }
  return csv_path + ".units.csv";
}

CsvRecorder::CsvRecorder(const std::string& path, const std::vector<Output>& outputs) : csv_(path) {
  if (!csv_.is_stream()) {
    units_ = std::make_unique<OutputFile>(units_path(path));
    units_->write("name,unit\ntime,s\n");
    for (const Output& output : outputs) {
      units_->write(fmt::format("{},{}\n", csv_field(output.name), csv_field(output.unit)));
    }
  }
  std::string header = "time";
  for (const Output& output : outputs) {
    header += ',';
    header += csv_field(output.name);
  }
  header += "\n";
  csv_.write(header);
}

// Each value in the shortest form that reads back to the same double: exact, and the
// fastest way to print one (a fixed precision costs several times as much).
void CsvRecorder::record(double t, std::span<const double> values) {
  line_.clear();
  fmt::format_to(std::back_inserter(line_), FMT_COMPILE("{}"), t);
  for (double value : values) fmt::format_to(std::back_inserter(line_), FMT_COMPILE(",{}"), value);
  line_.push_back('\n');
  csv_.write(std::string_view(line_.data(), line_.size()));
  ++rows_;
}

void CsvRecorder::commit() {
  // Both written out before either replaces an older file: a full disk must not leave
  // new units beside an old CSV.
  if (units_) units_->finish();
  csv_.finish();
  if (units_) units_->commit();
  csv_.commit();
}

std::vector<double> MemoryRecorder::column(std::size_t index) const {
  std::vector<double> values;
  values.reserve(rows.size());
  for (const auto& row : rows) values.push_back(row.at(index));
  return values;
}

}  // namespace hpsim
