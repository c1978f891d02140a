#include "study/case_metrics.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>

#include "framework/analysis/comfort.hpp"
#include "framework/core/suggest.hpp"

namespace hpsim::study_detail {

namespace {

int column_of(const Model& model, const std::string& name) {
  for (std::size_t i = 0; i < model.outputs.size(); ++i) {
    if (model.outputs[i].name == name) return static_cast<int>(i);
  }
  std::vector<std::string> known;
  for (const Output& output : model.outputs) known.push_back(output.name);
  throw std::runtime_error(fmt::format("the model records no output '{}'{} (outputs: {})", name,
                                       did_you_mean(name, known), fmt::join(known, ", ")));
}

bool is_loop(const std::string& statistic) { return statistic.starts_with("loop_"); }

bool is_weighted(const std::string& statistic) {
  return statistic == "wk_rms" || statistic == "wd_rms" || statistic == "wk_vdv" ||
         statistic == "wd_vdv";
}

// "p95", "p99", "p50": a percentile of the window's samples; its number, or nullopt.
std::optional<double> percentile_of(const std::string& statistic) {
  if (statistic.size() < 2 || statistic[0] != 'p' || statistic.size() > 3) return std::nullopt;
  int number = 0;
  for (char digit : statistic.substr(1)) {
    if (!std::isdigit(static_cast<unsigned char>(digit))) return std::nullopt;
    number = number * 10 + (digit - '0');
  }
  if (number < 1 || number > 99) return std::nullopt;
  return number;
}

// Needs the window's samples, not only its running sums.
bool keeps_samples(const std::string& statistic) {
  return is_weighted(statistic) || percentile_of(statistic).has_value();
}

// The q-th percentile (0-100) with linear interpolation between the two nearest ranks,
// numpy's default: position q/100 (n - 1) in the sorted samples.
double percentile(std::vector<double> samples, double q) {
  std::sort(samples.begin(), samples.end());
  const double position = q / 100.0 * static_cast<double>(samples.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, samples.size() - 1);
  return samples[below] +
         (position - static_cast<double>(below)) * (samples[above] - samples[below]);
}

Weighting weighting_of(const std::string& statistic) {
  return statistic[1] == 'k' ? Weighting::kWk : Weighting::kWd;
}

double loop_value(const std::string& statistic, const DamperLoopMetrics& loop) {
  const std::map<std::string, std::optional<double>> loop_values = {
      {"loop_energy", loop.energy_per_cycle},
      {"loop_force_mode1", loop.force_mode1},
      {"loop_force_mode2", loop.force_mode2},
      {"loop_force_mode3", loop.force_mode3},
      {"loop_force_mode4", loop.force_mode4},
      {"loop_hysteresis_rebound", loop.rebound_hysteresis},
      {"loop_hysteresis_compression", loop.compression_hysteresis}};
  const std::optional<double> value = loop_values.at(statistic);
  if (!value) {
    throw std::runtime_error(fmt::format("{}: the loop does not reach that branch", statistic));
  }
  return *value;
}

}  // namespace

const std::vector<std::string>& statistic_names() {
  static const std::vector<std::string> names = {"rms",
                                                 "mean",
                                                 "min",
                                                 "max",
                                                 "peak_to_peak",
                                                 "absmax",
                                                 "crest_factor",
                                                 "p50",
                                                 "p90",
                                                 "p95",
                                                 "p99",
                                                 "wk_rms",
                                                 "wd_rms",
                                                 "wk_vdv",
                                                 "wd_vdv",
                                                 "loop_energy",
                                                 "loop_force_mode1",
                                                 "loop_force_mode2",
                                                 "loop_force_mode3",
                                                 "loop_force_mode4",
                                                 "loop_hysteresis_rebound",
                                                 "loop_hysteresis_compression"};
  return names;
}

bool computes_statistic(const std::string& statistic) {
  const std::vector<std::string>& names = statistic_names();
  return std::find(names.begin(), names.end(), statistic) != names.end() ||
         percentile_of(statistic).has_value();
}

std::string metric_problem(const MetricSpec& metric, const Model& model) {
  try {
    (void)column_of(model, metric.output);
    if (is_loop(metric.statistic)) {
      (void)column_of(model, "displacement");
      (void)column_of(model, "velocity");
    }
    if (is_weighted(metric.statistic))
      check_weighting_interval(weighting_of(metric.statistic), model.settings.output_interval);
  } catch (const std::exception& error) {
    return fmt::format("metric '{}': {}", metric.name, error.what());
  }
  return "";
}

void check_metrics_before_run(const Study& study, const Model& model) {
  check_metrics_window(study.metrics_from, model.settings.t_end, "metrics_from");
  for (const MetricSpec& metric : study.metrics) {
    const std::string problem = metric_problem(metric, model);
    if (!problem.empty()) throw std::invalid_argument(problem);
  }
}

CaseMetrics::CaseMetrics(const Study& study, const Model& model, OutputSink* next)
    : study_(study), model_(model), statistics_(model.outputs.size(), study.metrics_from, next) {
  for (const MetricSpec& metric : study.metrics) {
    const int column = column_of(model, metric.output);
    columns_.push_back(column);
    if (keeps_samples(metric.statistic)) window_samples_.try_emplace(column);
    if (is_loop(metric.statistic)) {
      displacement_ = column_of(model, "displacement");
      velocity_ = column_of(model, "velocity");
      loops_.try_emplace({column, metric.period}, metric.period);
    }
  }
}

void CaseMetrics::record(double t, std::span<const double> values) {
  statistics_.record(t, values);
  if (in_metrics_window(t, study_.metrics_from)) {
    if (std::isnan(window_start_)) window_start_ = t;
    window_end_ = t;
    for (auto& [column, samples] : window_samples_) samples.push_back(values[column]);
  }
  // The loop is the run's last period, whatever the window.
  for (auto& [key, loop] : loops_) {
    loop.add(t, values[displacement_], values[velocity_], values[key.first]);
  }
}

double CaseMetrics::value(std::size_t index) const {
  const MetricSpec& metric = study_.metrics[index];
  const int column = columns_[index];
  const OutputStatistics& window = statistics_.statistics()[column];
  if (window.count == 0) throw std::runtime_error("no samples after metrics_from");
  const std::string& statistic = metric.statistic;
  if (is_loop(statistic)) {
    return loop_value(statistic, loops_.at({column, metric.period}).analyze(metric.velocity));
  }
  if (is_weighted(statistic)) {
    // With one sample there is no interval to weight at.
    if (window.count < 2) {
      throw std::runtime_error(
          fmt::format("{} needs at least two samples after metrics_from", statistic));
    }
    const double dt = (window_end_ - window_start_) / static_cast<double>(window.count - 1);
    const std::vector<double> weighted =
        apply_weighting(weighting_of(statistic), window_samples_.at(column), dt);
    if (statistic.ends_with("vdv")) return vibration_dose_value(weighted, dt);
    OutputStatistics weighted_statistics;
    for (double value : weighted) weighted_statistics.add(value);
    return weighted_statistics.rms();
  }
  if (const std::optional<double> q = percentile_of(statistic)) {
    return percentile(window_samples_.at(column), *q);
  }
  const double absolute_maximum = std::max(std::abs(window.minimum), std::abs(window.maximum));
  if (statistic == "absmax") return absolute_maximum;
  if (statistic == "crest_factor") {
    if (!(window.rms() > 0.0)) throw std::runtime_error("crest_factor of a signal whose RMS is 0");
    return absolute_maximum / window.rms();
  }
  if (statistic == "rms") return window.rms();
  if (statistic == "mean") return window.mean();
  if (statistic == "min") return window.minimum;
  if (statistic == "max") return window.maximum;
  return window.peak_to_peak();
}

std::string CaseMetrics::unit(std::size_t index) const {
  const MetricSpec& metric = study_.metrics[index];
  if (metric.statistic.ends_with("vdv")) return "m/s^1.75";
  if (metric.statistic == "crest_factor") return "1";
  if (metric.statistic == "loop_energy") return "J";
  if (is_loop(metric.statistic)) return "N";
  return model_.outputs[columns_[index]].unit;
}

}  // namespace hpsim::study_detail
