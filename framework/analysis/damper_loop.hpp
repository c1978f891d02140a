// F-V and F-D loop metrics of a damper driven through a periodic stroke.
//
// Modes as in the paper (Sec. 3.2), with z the extension and v = dz/dt:
//   mode 1: z > 0, v < 0    mode 2: z < 0, v < 0    mode 3: z < 0, v > 0    mode 4: z > 0, v > 0
// The force at a velocity v* is read on each branch of the last full cycle: at +v* on the
// mode-3 and mode-4 branches, at -v* on mode 1 and mode 2. Their difference is the
// hysteresis width at that velocity. The loop area is the energy dissipated per cycle,
// integral F v dt, which equals the F-D loop area (closed integral of F dz).
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace hpsim {

struct DamperLoopMetrics {
  double cycle_start = 0.0, cycle_end = 0.0;
  double velocity = 0.0;  // v*
  std::optional<double> force_mode1, force_mode2, force_mode3, force_mode4;
  std::optional<double> rebound_hysteresis;      // |F4 - F3| at +v*
  std::optional<double> compression_hysteresis;  // |F1 - F2| at -v*
  double energy_per_cycle = 0.0;                 // integral F v dt
  double fd_loop_area = 0.0;                     // closed integral F dz
  double max_force = 0.0, min_force = 0.0, max_velocity = 0.0;
};

// Analyzes the last `period` of the signals (times increasing).
DamperLoopMetrics analyze_damper_loop(const std::vector<double>& time,
                                      const std::vector<double>& displacement,
                                      const std::vector<double>& velocity,
                                      const std::vector<double>& force, double period,
                                      double at_velocity);

// The samples analyze_damper_loop() reads of a run, kept as the run records them: only the
// last `period` and the sample before it (three at least, which the analysis needs), so that
// a long run costs one period. Analyzing them gives what analyzing the whole run gives: the
// sample before the period shows that the run covers one.
class DamperLoopWindow {
 public:
  explicit DamperLoopWindow(double period) : period_(period) {}
  void add(double time, double displacement, double velocity, double force);
  // analyze_damper_loop() of the run so far; throws std::invalid_argument as it does.
  DamperLoopMetrics analyze(double at_velocity) const;

 private:
  struct Sample {
    double time, displacement, velocity, force;
  };
  double period_;
  std::deque<Sample> samples_;  // oldest first
};

std::string format_damper_loop(const DamperLoopMetrics& metrics);

}  // namespace hpsim
