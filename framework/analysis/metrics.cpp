#include "framework/analysis/metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hpsim {

void OutputStatistics::add(double value) {
  ++count;
  sum += value;
  sum_of_squares += value * value;
  minimum = std::min(minimum, value);
  maximum = std::max(maximum, value);
}

double OutputStatistics::rms() const {
  return count ? std::sqrt(sum_of_squares / static_cast<double>(count)) : 0.0;
}

void check_metrics_window(double from, double t_end, const std::string& what) {
  if (from > t_end) {
    throw std::invalid_argument(
        fmt::format("{} {:g} s is later than the end of the run (t_end = {:g} s): no output "
                    "would fall in the metrics window",
                    what, from, t_end));
  }
}

bool in_metrics_window(double t, double from) { return t >= from - 1e-12; }

void MetricsRecorder::record(double t, std::span<const double> values) {
  if (in_metrics_window(t, from_)) {
    for (std::size_t i = 0; i < values.size(); ++i) statistics_[i].add(values[i]);
  }
  if (next_ != nullptr) next_->record(t, values);
}

std::string format_metrics(const std::vector<Output>& outputs,
                           const std::vector<OutputStatistics>& statistics) {
  std::string text =
      "| output | unit | RMS | mean | min | max | peak-to-peak |\n"
      "|---|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputStatistics& s = statistics[i];
    text +=
        fmt::format("| {} | {} | {:.6g} | {:.6g} | {:.6g} | {:.6g} | {:.6g} |\n", outputs[i].name,
                    outputs[i].unit, s.rms(), s.mean(), s.minimum, s.maximum, s.peak_to_peak());
  }
  return text;
}

}  // namespace hpsim
