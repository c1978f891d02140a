// The integrator behind simulate() and start_state() (solvers/simulator.hpp): IDA on a
// System, stopping at sample hits and time events, firing zero crossings and restarting
// after every discrete change. Internal to the library.
//
// Its set-up, run loop and discrete changes are in solvers/simulator.cpp; what it reports
// when the integration fails is in solvers/integration_failure.cpp.
#pragma once

#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/output_sink.hpp"
#include "solvers/ida_callbacks.hpp"
#include "solvers/range_checks.hpp"
#include "solvers/simulator.hpp"
#include "solvers/sundials_handles.hpp"

namespace hpsim::solvers_detail {

class Integrator {
 public:
  // Creates IDA and its solver, the vectors, and the start state (after any static solve or
  // trim). Throws SimulationError if it cannot.
  Integrator(System& system, const SimulationSettings& settings, RunMonitor* monitor);

  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // The consistent state at t_start after any static solve or settling.
  void start_state(std::vector<double>& y, std::vector<double>& yp);

  SolverStatistics run(OutputSink& sink);

 private:
  enum class Stop { kRoot, kStopTime };
  // Zero crossings at one instant beyond this count are chattering, not physics.
  static constexpr int kMaxEventsAtOneInstant = 100;

  // Times within the clock's tolerance; an infinite time (no event yet, none to come) is
  // the same as itself only.
  static bool same_time(double a, double b);
  static double time_tolerance(double t);
  // A double resolves t only to about 1e-16 |t|: far from t = 0 an output interval, let
  // alone a step, can be below what the clock can tell apart.
  static double time_resolution(double t);
  void check_time_resolution() const;

  // The unknowns and their rates where IDA keeps them.
  double* y_data() const { return N_VGetArrayPointer(y_.get()); }
  double* yp_data() const { return N_VGetArrayPointer(yp_.get()); }

  double sample_time(std::size_t group) const;
  void check(int flag, const char* call);

  void start(double t0);
  template <class Change>
  void discrete_change(double t, double t_next, Stop stop, Change&& change);
  void make_modes_consistent(double t, double t_next);
  void count_event_at(double t, const std::vector<int>& found);
  bool fire_samples(double t);
  void settle(double t0);
  void init_roots();
  void make_consistent(double t_next);
  void restart(double t, double t_next);
  void record(OutputSink& sink, double t, N_Vector y, N_Vector yp);
  void collect_statistics();

  // In solvers/integration_failure.cpp.
  [[noreturn]] void fail_chattering(double t, const std::vector<int>& found);
  [[noreturn]] void fail(int flag, const std::string& stage);
  std::string unconnected_ports() const;
  // Also adds the unknowns it lists to `culprits`.
  std::string largest_errors(std::vector<std::string>& culprits);

  System& system_;
  const SimulationSettings& settings_;
  CallbackData data_;
  RangeChecks range_checks_;
  // The SUNDIALS objects, declared so that IDA is destroyed first and the context last.
  UniqueContext context_;
  UniqueVector y_;
  UniqueVector yp_;
  UniqueVector output_y_;  // interpolated at an output time
  UniqueVector output_yp_;
  UniqueVector weights_;
  UniqueMatrix matrix_;
  UniqueLinearSolver solver_;
  UniqueIdaMemory ida_;
  SolverStatistics statistics_;
  std::vector<double> outputs_;
  std::vector<long long> next_sample_;
  long long steps_since_output_ = 0;
  int events_at_instant_ = 0;
  bool time_event_due_ = false;  // a component's equations jump at the current stop
  double last_event_time_ = -kInfinity;
};

}  // namespace hpsim::solvers_detail
