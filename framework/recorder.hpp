// Writes a model's outputs to CSV, atomically: rows go to a temporary file that is
// renamed over the target only when the run completes, so a failed or interrupted
// run leaves no partial result.
//
// OUT.csv: header "time,<output names...>", one row per output time, values in SI.
// OUT.units.csv: "name,unit" for time and every output (the units sidecar).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "framework/model.hpp"
#include "solvers/simulator.hpp"

namespace hpsim {

class CsvRecorder final : public OutputSink {
 public:
  CsvRecorder(const std::string& path, const std::vector<Output>& outputs);
  ~CsvRecorder() override;  // removes the temporary file unless commit() ran
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  void record(double t, std::span<const double> values) override;
  // Flushes and renames the temporary files into place; throws on I/O failure.
  void commit();
  std::size_t rows() const { return rows_; }

  // "out.csv" -> "out.units.csv"
  static std::string units_path(const std::string& csv_path);

 private:
  std::string path_;
  std::string temporary_;
  std::string units_temporary_;
  std::FILE* file_ = nullptr;
  std::size_t rows_ = 0;
  bool committed_ = false;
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
