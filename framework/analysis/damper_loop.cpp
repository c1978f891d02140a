#include "framework/analysis/damper_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hpsim {

namespace {

// The earliest sample time in the cycle that ends at `end`.
double cycle_cutoff(double end, double period) { return end - period - 1e-12; }

}  // namespace

DamperLoopMetrics analyze_damper_loop(const std::vector<double>& time,
                                      const std::vector<double>& displacement,
                                      const std::vector<double>& velocity,
                                      const std::vector<double>& force, double period,
                                      double at_velocity) {
  const std::size_t n = time.size();
  if (n < 3 || displacement.size() != n || velocity.size() != n || force.size() != n) {
    throw std::invalid_argument("loop analysis needs equally long signals of 3 samples or more");
  }
  if (!(period > 0.0) || time.back() - time.front() < period * (1.0 - 1e-9)) {
    throw std::invalid_argument(fmt::format("the run covers {:g} s, less than one period of {:g} s",
                                            time.back() - time.front(), period));
  }
  DamperLoopMetrics metrics;
  metrics.velocity = at_velocity;
  metrics.cycle_end = time.back();
  metrics.cycle_start = time.back() - period;
  const auto first = static_cast<std::size_t>(
      std::lower_bound(time.begin(), time.end(), cycle_cutoff(time.back(), period)) - time.begin());
  metrics.max_force = -INFINITY;
  metrics.min_force = INFINITY;
  for (std::size_t i = first; i < n; ++i) {
    metrics.max_force = std::max(metrics.max_force, force[i]);
    metrics.min_force = std::min(metrics.min_force, force[i]);
    metrics.max_velocity = std::max(metrics.max_velocity, std::fabs(velocity[i]));
    if (i == first) continue;
    const double dt = time[i] - time[i - 1];
    metrics.energy_per_cycle +=
        0.5 * (force[i] * velocity[i] + force[i - 1] * velocity[i - 1]) * dt;
    metrics.fd_loop_area +=
        0.5 * (force[i] + force[i - 1]) * (displacement[i] - displacement[i - 1]);
    // Branch crossings of +v* and -v*, interpolated linearly.
    for (double target : {at_velocity, -at_velocity}) {
      const double before = velocity[i - 1] - target;
      const double after = velocity[i] - target;
      if ((before < 0.0) == (after < 0.0) || before == after) continue;
      const double w = before / (before - after);
      const double z = displacement[i - 1] + w * (displacement[i] - displacement[i - 1]);
      const double f = force[i - 1] + w * (force[i] - force[i - 1]);
      if (target > 0.0) {
        (z < 0.0 ? metrics.force_mode3 : metrics.force_mode4) = f;
      } else {
        (z > 0.0 ? metrics.force_mode1 : metrics.force_mode2) = f;
      }
    }
  }
  if (metrics.force_mode3 && metrics.force_mode4) {
    metrics.rebound_hysteresis = std::fabs(*metrics.force_mode4 - *metrics.force_mode3);
  }
  if (metrics.force_mode1 && metrics.force_mode2) {
    metrics.compression_hysteresis = std::fabs(*metrics.force_mode1 - *metrics.force_mode2);
  }
  return metrics;
}

void DamperLoopWindow::add(double time, double displacement, double velocity, double force) {
  samples_.push_back({time, displacement, velocity, force});
  // A sample is dropped once the one after it is before the cycle too: times only grow.
  const double cutoff = cycle_cutoff(time, period_);
  while (samples_.size() > 3 && samples_[1].time < cutoff) samples_.pop_front();
}

DamperLoopMetrics DamperLoopWindow::analyze(double at_velocity) const {
  std::vector<double> time, displacement, velocity, force;
  for (const Sample& sample : samples_) {
    time.push_back(sample.time);
    displacement.push_back(sample.displacement);
    velocity.push_back(sample.velocity);
    force.push_back(sample.force);
  }
  return analyze_damper_loop(time, displacement, velocity, force, period_, at_velocity);
}

std::string format_damper_loop(const DamperLoopMetrics& m) {
  auto shown = [](const std::optional<double>& value) {
    return value ? fmt::format("{:.1f} N", *value) : std::string("(branch not reached)");
  };
  return fmt::format(
      "cycle {:g} .. {:g} s, peak velocity {:.3f} m/s\n"
      "force at +{:g} m/s: mode 3 (z<0) {}, mode 4 (z>0) {}, hysteresis {}\n"
      "force at -{:g} m/s: mode 1 (z>0) {}, mode 2 (z<0) {}, hysteresis {}\n"
      "force range {:.1f} .. {:.1f} N\n"
      "energy per cycle (integral F v dt) {:.3f} J, F-D loop area {:.3f} J\n",
      m.cycle_start, m.cycle_end, m.max_velocity, m.velocity, shown(m.force_mode3),
      shown(m.force_mode4), shown(m.rebound_hysteresis), m.velocity, shown(m.force_mode1),
      shown(m.force_mode2), shown(m.compression_hysteresis), m.min_force, m.max_force,
      m.energy_per_cycle, m.fd_loop_area);
}

}  // namespace hpsim
