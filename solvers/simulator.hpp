// Time integration of an assembled System with SUNDIALS IDA (variable-order BDF),
// exact sparse Jacobian factored by KLU (or dense LU for tiny systems).
//
// The run stops exactly at sample hits and at the components' time events, fires
// zero crossings found by IDA's root finding, and re-initializes (IDAReInit +
// IDACalcIC) after every discrete change. Outputs are interpolated by IDA at a fixed
// output interval.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/interruption.hpp"
#include "framework/model.hpp"
#include "framework/system.hpp"

namespace hpsim {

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
  std::size_t nonzeros = 0;
  std::string linear_solver;
};

// Receives the outputs at each output time.
class OutputSink {
 public:
  virtual ~OutputSink() = default;
  virtual void record(double t, std::span<const double> values) = 0;
};

// The integration failed; what() holds the time, IDA's error, the variables and
// components most responsible, and a hint.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Integrates `system` over model.settings, recording outputs into `sink`. Throws
// SimulationError when it fails or exceeds settings.max_wall, InterruptedError when
// interrupted.
SolverStatistics simulate(System& system, const SimulationSettings& settings, OutputSink& sink);

// The consistent start state (y, y') at t_start, after `start: equilibrium` or `settle`.
void start_state(System& system, const SimulationSettings& settings, std::vector<double>& y,
                 std::vector<double>& yp);

}  // namespace hpsim
