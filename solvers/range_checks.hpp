// The physical ranges (RangeSpec) a run checks its state against: at every accepted step
// and after every discrete change (solvers/integrator.hpp). Internal to the library.
#pragma once

#include <vector>

#include "framework/assembly/system.hpp"
#include "solvers/simulator.hpp"

namespace hpsim::solvers_detail {

class RangeChecks {
 public:
  RangeChecks(System& system, ViolationPolicy policy, RunMonitor* monitor);

  // Checks every declared physical range at (t, y, y'). Under on_violation: error the first
  // violation throws a SimulationError; under warn it is reported once and the run goes on.
  void check(double t, const double* y, const double* yp);

  // After `start: settle`: a variable resting at or beyond a bound of its range (a damper
  // on its end stop) makes a start state nobody wants, even within the range's tolerance.
  void report_rest_at_limits(double t, const double* y, const double* yp);

  // Every range left so far, in the order they were first left.
  std::vector<RangeViolation> violations() const;

 private:
  void record_violation(std::size_t check_index, double t, double value, double distance,
                        double crossing);

  System& system_;
  ViolationPolicy policy_;
  RunMonitor* monitor_ = nullptr;
  std::vector<double> range_values_;
  std::vector<double> distances_, previous_distances_;  // distance_outside() per check
  double previous_check_time_ = 0.0;
  std::vector<int> first_violation_;  // per range check: index into violations_, or -1
  std::vector<RangeViolation> violations_;
  std::vector<double> worst_distance_;
};

}  // namespace hpsim::solvers_detail
