#include "solvers/range_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace hpsim {

std::string RangeViolation::message() const {
  const std::string where = location.line > 0 ? location.to_string() + ": " : "";
  const std::string unit_suffix = unit.empty() || unit == "1" ? "" : " " + unit;
  const std::string crossed =
      crossing_time < time ? fmt::format(" (it crossed the bound near t = {:.6g} s)", crossing_time)
                           : "";
  return fmt::format(
      "{}component '{}' ({}): at t = {:.9g} s {} = {:.6g}{} left its physical range {}{} ({})",
      where, component, type, time, subject, value, unit_suffix, bounds, crossed, description);
}

namespace solvers_detail {

namespace {

// How far `value` lies outside `range` (its bounds widened by its tolerance), >= 0; a
// value inside gives minus its distance to the nearer bound; a NaN is outside by infinity.
double distance_outside(const RangeSpec& range, double value) {
  if (std::isnan(value)) return kInfinity;
  const Bounds& bounds = range.bounds;
  const double lowest = bounds.lower - range.tolerance;
  const double highest = bounds.upper + range.tolerance;
  // An open bound without slack excludes the bound itself: a gas volume of exactly 0.
  const double at_open_bound = std::numeric_limits<double>::min();
  if (value < lowest || (bounds.lower_open && range.tolerance == 0.0 && value == lowest))
    return std::max(lowest - value, at_open_bound);
  if (value > highest || (bounds.upper_open && range.tolerance == 0.0 && value == highest))
    return std::max(value - highest, at_open_bound);
  return -std::min(value - lowest, highest - value);
}

std::string bounds_text(const RangeSpec& range, const std::string& unit) {
  std::string text = range.bounds.to_string(unit);
  if (range.tolerance > 0.0) {
    text += fmt::format(" (within {:g}{})", range.tolerance,
                        unit.empty() || unit == "1" ? "" : " " + unit);
  }
  return text;
}

}  // namespace

RangeChecks::RangeChecks(System& system, ViolationPolicy policy, RunMonitor* monitor)
    : system_(system), policy_(policy), monitor_(monitor) {
  first_violation_.assign(system.range_checks().size(), -1);
}

void RangeChecks::check(double t, const double* y, const double* yp) {
  const auto& checks = system_.range_checks();
  if (checks.empty()) return;
  range_values_.resize(checks.size());
  system_.range_values(t, y, yp, range_values_.data());
  distances_.resize(checks.size());
  const bool compare = previous_distances_.size() == checks.size();
  for (std::size_t k = 0; k < checks.size(); ++k) {
    distances_[k] = distance_outside(checks[k].range, range_values_[k]);
    if (distances_[k] < 0.0) continue;
    // Where the bound was crossed, between the last check inside and this one.
    double crossing = t;
    if (compare && previous_distances_[k] < 0.0 && std::isfinite(distances_[k])) {
      crossing = previous_check_time_ + (t - previous_check_time_) * -previous_distances_[k] /
                                            (distances_[k] - previous_distances_[k]);
    }
    record_violation(k, t, range_values_[k], distances_[k], crossing);
  }
  previous_distances_.swap(distances_);
  previous_check_time_ = t;
}

void RangeChecks::record_violation(std::size_t check_index, double t, double value, double distance,
                                   double crossing) {
  int& index = first_violation_[check_index];
  if (index >= 0) {
    RangeViolation& seen = violations_[index];
    ++seen.steps;
    if (distance > worst_distance_[index]) {
      worst_distance_[index] = distance;
      seen.worst_time = t;
      seen.worst_value = value;
    }
    return;
  }
  const RangeCheck& check = system_.range_checks()[check_index];
  const ComponentInstance& instance = system_.model().components[check.component];
  const Declaration& declaration = instance.component->declaration();
  RangeViolation violation;
  violation.component = instance.name;
  violation.type = instance.type->name;
  violation.location = instance.location;
  violation.subject = declaration.range_subject(check.range);
  violation.unit = declaration.range_unit(check.range);
  violation.bounds = bounds_text(check.range, violation.unit);
  violation.description = check.range.description;
  violation.time = violation.worst_time = t;
  violation.crossing_time = crossing;
  violation.value = violation.worst_value = value;
  violation.steps = 1;
  if (policy_ == ViolationPolicy::kError) {
    throw SimulationError(
        fmt::format(
            "simulation stopped at t = {:.9g} s: {}\nhint: the model has left the range its "
            "equations hold in; look at what drives it there (a flow drawn from a closed volume, "
            "a load beyond what the design carries, a parameter far from its usual value). With "
            "on_violation: warn the run goes on and lists every variable that leaves its range",
            t, violation.message()),
        t, {violation.component});
  }
  index = static_cast<int>(violations_.size());
  violations_.push_back(violation);
  worst_distance_.push_back(distance);
  if (monitor_ != nullptr) monitor_->warning(violation.message());
}

void RangeChecks::report_rest_at_limits(double t, const double* y, const double* yp) {
  const auto& checks = system_.range_checks();
  if (checks.empty() || monitor_ == nullptr) return;
  std::vector<double> values(checks.size());
  system_.range_values(t, y, yp, values.data());
  for (std::size_t k = 0; k < checks.size(); ++k) {
    RangeSpec exact = checks[k].range;
    exact.tolerance = 0.0;
    if (distance_outside(exact, values[k]) < 0.0) continue;
    const Declaration& declaration =
        system_.model().components[checks[k].component].component->declaration();
    const std::string unit = declaration.range_unit(exact);
    monitor_->warning(fmt::format(
        "{}: {} rests at the limit of its range after `start: settle`: {} = {:.6g} {}, range "
        "{} ({}); the model starts there",
        system_.model().components[checks[k].component].location.to_string(),
        system_.component_label(checks[k].component), declaration.range_subject(exact), values[k],
        unit, bounds_text(exact, unit), exact.description));
  }
}

std::vector<RangeViolation> RangeChecks::violations() const { return violations_; }

}  // namespace solvers_detail

}  // namespace hpsim
