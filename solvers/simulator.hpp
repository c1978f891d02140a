// Time integration of an assembled System with SUNDIALS IDA (variable-order BDF),
// exact sparse Jacobian factored by KLU (or dense LU for tiny systems).
//
// The run stops exactly at sample hits and at the components' time events, fires
// zero crossings found by IDA's root finding, and re-initializes (IDAReInit +
// IDACalcIC) after every discrete change. Outputs are interpolated by IDA at a fixed
// output interval.
#pragma once

#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/interruption.hpp"
#include "framework/core/model.hpp"
#include "framework/core/output_sink.hpp"

namespace hpsim {

// A physical range (RangeSpec) that a run left: the first accepted step outside it, the
// farthest outside, and how many accepted steps were outside.
struct RangeViolation {
  std::string component;  // instance name
  std::string type;
  SourceLocation location;  // of the component in its netlist
  std::string subject;      // "p at port a", "force"
  std::string unit;
  std::string bounds;  // "> 0 Pa"
  std::string description;
  double time = 0.0, value = 0.0;  // first accepted step outside
  double crossing_time = 0.0;      // where the bound was crossed, interpolated from the step before
  double worst_time = 0.0, worst_value = 0.0;  // farthest outside
  long steps = 0;                              // accepted steps outside
  // "t = 3.8 s: component 'tyre' (vehicle.tyre_vertical) force = -9021 N left its
  // physical range >= 0 N (why)"
  std::string message() const;
};

// An incident counter (Builder::incident_counter) that is not zero at the end of a run.
struct Incident {
  std::string component;
  std::string name;
  std::string description;
  double count = 0.0;
};

struct SolverStatistics {
  long steps = 0;
  long residual_evaluations = 0;
  long jacobian_evaluations = 0;
  long nonlinear_iterations = 0;
  long error_test_failures = 0;
  long convergence_failures = 0;
  long zero_crossing_events = 0;
  long sample_hits = 0;
  long restarts = 0;
  std::size_t unknowns = 0;
  std::size_t nonzeros = 0;               // in the assembled pattern at the end of the run
  std::size_t nonzeros_ever_nonzero = 0;  // of those, the ones nonzero in some Jacobian
  std::string linear_solver;
  std::vector<RangeViolation> violations;  // on_violation: warn; empty after a clean run
  std::vector<Incident> incidents;
  std::vector<TrimmedValue> trimmed;  // what the model's trim solved (Model::trim)
  int trim_steps = 0;                 // pseudo-time steps of the trimmed settle, if any
};

// What a run tells its caller while it goes (the CLI prints, a batch collects).
class RunMonitor {
 public:
  virtual ~RunMonitor() = default;
  // A physical range left for the first time (under on_violation: warn), or a start state
  // resting at a range's limit after `start: settle`.
  virtual void warning(const std::string& message) = 0;
};

// The integration failed; what() holds the time, IDA's error, the variables and
// components most responsible, and a hint. When the failure has a time, time() is it and
// culprits() names what what() blames: the unknowns with the largest error, the component
// with a non-finite value or that left its range, the chattering zero crossings.
class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(const std::string& message)
      : SimulationError(message, std::numeric_limits<double>::quiet_NaN(), {}) {}
  SimulationError(const std::string& message, double time, std::vector<std::string> culprits)
      : std::runtime_error(message), time_(time), culprits_(std::move(culprits)) {}
  // NaN when the failure is not at a time of the run (a start that cannot begin).
  double time() const { return time_; }
  const std::vector<std::string>& culprits() const { return culprits_; }

 private:
  double time_;
  std::vector<std::string> culprits_;
};

// Integrates `system` over model.settings, recording outputs into `sink`. Throws
// SimulationError when it fails or exceeds settings.max_wall, InterruptedError when
// interrupted.
// Lines for the end of a run: each variable that left its physical range (first and worst
// value, how many accepted steps), each non-zero incident counter. Empty after a clean run.
std::vector<std::string> summarize_warnings(const SolverStatistics& statistics);

// Under on_violation: warn, each variable that leaves its physical range is reported to
// `monitor` (if given) the first time and listed in the statistics; under error the run
// stops with a SimulationError naming it.
SolverStatistics simulate(System& system, const SimulationSettings& settings, OutputSink& sink,
                          RunMonitor* monitor = nullptr);

// The consistent start state (y, y') at t_start, after `start: equilibrium` or `settle`.
void start_state(System& system, const SimulationSettings& settings, std::vector<double>& y,
                 std::vector<double>& yp);

}  // namespace hpsim
