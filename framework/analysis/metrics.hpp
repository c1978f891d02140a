// Streaming statistics of recorded outputs: RMS, mean, min, max, peak-to-peak, without
// storing the run. Samples are the outputs at the fixed output interval.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "framework/core/model.hpp"
#include "framework/core/output_sink.hpp"

namespace hpsim {

struct OutputStatistics {
  std::size_t count = 0;
  double sum = 0.0;
  double sum_of_squares = 0.0;
  double minimum = std::numeric_limits<double>::infinity();
  double maximum = -std::numeric_limits<double>::infinity();

  void add(double value);
  double mean() const { return count ? sum / static_cast<double>(count) : 0.0; }
  double rms() const;
  double peak_to_peak() const { return count ? maximum - minimum : 0.0; }
};

// Throws std::invalid_argument, naming both times and `what` gave the start (e.g.
// "--metrics-from"), when a metrics window starting at `from` would hold no output of a
// run that ends at `t_end`: its statistics would be RMS 0, min inf, max -inf.
void check_metrics_window(double from, double t_end, const std::string& what);

// Whether an output at `t` falls in the metrics window that starts at `from`. Output times
// are t0 + k dt, which can round a hair below the `from` they stand for: 1e-12 s of slack.
bool in_metrics_window(double t, double from);

// Passes every record on to `next` (if any) and keeps statistics of the records in the
// window from `from` on (check_metrics_window first). Chaining sinks this way is how a
// run's outputs go to several places at once.
class MetricsRecorder final : public OutputSink {
 public:
  MetricsRecorder(std::size_t outputs, double from, OutputSink* next)
      : statistics_(outputs), from_(from), next_(next) {}
  void record(double t, std::span<const double> values) override;
  const std::vector<OutputStatistics>& statistics() const { return statistics_; }

 private:
  std::vector<OutputStatistics> statistics_;
  double from_;
  OutputSink* next_;
};

// A Markdown table: one row per output, with its unit.
std::string format_metrics(const std::vector<Output>& outputs,
                           const std::vector<OutputStatistics>& statistics);

}  // namespace hpsim
