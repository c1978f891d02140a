// A study's metrics of one case, computed from the run's outputs as the simulator records
// them, so that a case never holds its run in memory.
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "framework/analysis/damper_loop.hpp"
#include "framework/analysis/metrics.hpp"
#include "framework/core/model.hpp"
#include "framework/core/output_sink.hpp"
#include "study/study.hpp"

namespace hpsim::study_detail {

// Whether CaseMetrics computes `statistic`: one of statistic_names(), or any percentile
// "p1" to "p99".
bool computes_statistic(const std::string& statistic);
// The statistics by name, as errors list them ("rms", "wk_rms", "p95", "loop_energy", ...).
const std::vector<std::string>& statistic_names();

// What can be known to be wrong with `metric` before `model` runs, as "metric 'name':
// ...": an output the model does not record, a loop statistic without the rig's
// displacement and velocity, an output interval too coarse for a weighting; "" if nothing.
std::string metric_problem(const MetricSpec& metric, const Model& model);
// Throws std::invalid_argument for a `metrics_from` after the run's end or the first
// metric_problem() of the study's metrics.
void check_metrics_before_run(const Study& study, const Model& model);

// Keeps what the study's metrics need of each record and passes the record on to `next`.
// What a case holds while it runs:
// - rms, mean, min, max, peak_to_peak, absmax, crest_factor: the running statistics of
//   every output;
// - wk_rms, wd_rms, wk_vdv, wd_vdv and the percentiles p1..p99: the window's samples of
//   each such output, one double each, shared by the metrics of that output (a percentile
//   needs them all, as does the weighting). The ISO 2631-1 weighting is applied
//   to the whole window in the frequency domain (framework/analysis/comfort.hpp), the exact
//   analog weighting at any sample interval, which a recursive filter run sample by sample
//   cannot give; it needs the window's signal;
// - loop_*: the last period of the rig's displacement, velocity and the metric's output,
//   per output and period (DamperLoopWindow).
class CaseMetrics final : public OutputSink {
 public:
  // check_metrics_before_run() first.
  CaseMetrics(const Study& study, const Model& model, OutputSink* next);
  void record(double t, std::span<const double> values) override;

  // The study's metric `index` of the run recorded so far; throws std::runtime_error when
  // the run cannot give it (no samples after metrics_from, a loop branch not reached).
  double value(std::size_t index) const;
  std::string unit(std::size_t index) const;

 private:
  const Study& study_;
  const Model& model_;
  MetricsRecorder statistics_;
  std::vector<int> columns_;  // per metric: the output it reads
  // The window: its first and last output times, and the samples a weighting reads.
  double window_start_ = std::numeric_limits<double>::quiet_NaN();
  double window_end_ = 0.0;
  std::map<int, std::vector<double>> window_samples_;         // by output
  int displacement_ = -1, velocity_ = -1;                     // the rig's, for loop metrics
  std::map<std::pair<int, double>, DamperLoopWindow> loops_;  // by output and period
};

}  // namespace hpsim::study_detail
