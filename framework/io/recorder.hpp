// Writes a model's outputs to CSV, atomically: rows go to a temporary file that is
// renamed over the target only when the run completes, so a failed or interrupted
// run leaves no partial result (framework/io/output_file.hpp).
//
// OUT.csv: header "time,<output names...>", one row per output time, values in SI.
// OUT.units.csv: "name,unit" for time and every output (the units sidecar). Not written
// when OUT is a character device, a FIFO or an open descriptor (/dev/stdout): a sidecar
// beside /dev/null would be a file in /dev.
#pragma once

#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "framework/core/model.hpp"
#include "framework/core/output_sink.hpp"
#include "framework/io/output_file.hpp"

namespace hpsim {

class CsvRecorder final : public OutputSink {
 public:
  // Throws OutputError when `path` cannot be written (nothing is left behind then).
  CsvRecorder(const std::string& path, const std::vector<Output>& outputs);
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  void record(double t, std::span<const double> values) override;
  // Writes out both files, then renames them into place; throws OutputError on I/O
  // failure. Unless it succeeds, destruction removes the temporary files.
  void commit();
  std::size_t rows() const { return rows_; }
  // False when the CSV goes to a character device, FIFO or open descriptor.
  bool writes_units() const { return units_ != nullptr; }

  // "out.csv" -> "out.units.csv"
  static std::string units_path(const std::string& csv_path);

 private:
  fmt::memory_buffer line_;  // one row, reused
  OutputFile csv_;
  std::unique_ptr<OutputFile> units_;
  std::size_t rows_ = 0;
};

// Keeps outputs in memory (tests, metrics).
class MemoryRecorder final : public OutputSink {
 public:
  void record(double t, std::span<const double> values) override {
    times.push_back(t);
    rows.emplace_back(values.begin(), values.end());
  }
  std::vector<double> times;
  std::vector<std::vector<double>> rows;
  std::vector<double> column(std::size_t index) const;
};

}  // namespace hpsim
