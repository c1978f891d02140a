// The trimmed settle of `start: settle` with a trim (solve_trimmed_rest in
// solvers/static_equilibrium.hpp): implicit Euler steps of growing pseudo-time, each a
// KINSOL solve of a RestProblem over all unknowns, until the model is at rest.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "framework/assembly/trim.hpp"
#include "solvers/rest_problem.hpp"
#include "solvers/rest_solver.hpp"
#include "solvers/simulator.hpp"
#include "solvers/static_equilibrium.hpp"

namespace hpsim {

namespace {

using solvers_detail::reporting_errors;
using solvers_detail::RestProblem;
using solvers_detail::RestSolver;
using solvers_detail::trim_state;
using solvers_detail::trimmed_values;

// Pseudo-time steps of the trimmed settle: the first, the growth per step, the most.
constexpr double kFirstStep = 1.0;       // of settle_time
constexpr double kSmallestStep = 1e-12;  // of settle_time, after failed solves
constexpr double kStepGrowth = 10.0;
constexpr int kMostSteps = 100;
// At rest: a step of settle_time changes no velocity, algebraic unknown or trim value by
// more than this much of its nominal,
constexpr double kRestChange = 1e-12;
// or what still changes does so this much less slowly from one such step to the next: a
// mode much slower than settle_time (a circuit leaking through a pin hole), which the settle
// too leaves as it is.
constexpr double kSlowModeRatio = 0.5;

// The settle's damping on while it lives.
class Settling {
 public:
  Settling(System& system, double t0, double damping) : system_(system) {
    system_.set_settling(true, t0, damping);
  }
  ~Settling() { system_.set_settling(false); }
  Settling(const Settling&) = delete;
  Settling& operator=(const Settling&) = delete;

 private:
  System& system_;
};

// Switches every mode the state contradicts (a zero-crossing function above zero); true if any.
bool switch_contradicted_modes(System& system, double t0, const std::vector<double>& y,
                               const std::vector<double>& yp) {
  const int count = system.num_zero_crossings();
  if (count == 0) return false;
  std::vector<double> g(count);
  std::vector<int> found(count, 0);
  system.zero_crossings(t0, y.data(), yp.data(), g.data());
  bool any = false;
  for (int k = 0; k < count; ++k) {
    if (g[k] > 0.0) {
      found[k] = 1;
      any = true;
    }
  }
  if (any) system.handle_zero_crossings(t0, y.data(), yp.data(), found.data());
  return any;
}

EquilibriumReport trimmed_rest(System& system, double t0, double settle_time, double damping,
                               std::vector<double>& y) {
  TrimParameters trim(system.model());
  const Settling settling(system, t0, damping);
  std::vector<int> everything(system.size());
  for (int i = 0; i < system.size(); ++i) everything[i] = i;
  RestProblem problem(system, t0, everything, everything, &trim);
  std::vector<int> checked = system.damped_velocities();
  for (int i = 0; i < system.size(); ++i) {
    if (system.differential()[i] < 0.5) checked.push_back(i);
  }
  EquilibriumReport report;
  report.unknowns = static_cast<int>(problem.size());
  std::vector<double> previous = y;
  std::vector<double> theta = trim.start_values();
  std::vector<double> u(problem.size());
  double h = kFirstStep * settle_time;
  double last_full_change = kInfinity;  // at the last step of h = settle_time
  bool at_rest = false;
  while (!at_rest) {
    if (report.steps == kMostSteps) {
      throw SimulationError(fmt::format(
          "trim: no rest found in {} pseudo-time steps of up to settle_time = {:g} s (the "
          "trimmed settle of `start: settle`){}\nhint: a model that keeps moving (a mode that "
          "switches back and forth, a degree of freedom nothing holds) has no rest to trim",
          kMostSteps, settle_time, trim_state(problem)));
    }
    problem.set_step(h, previous);
    problem.set_state(previous);
    problem.set_theta(theta);
    problem.pack(u.data());
    problem.unpack(u.data());
    if (report.steps == 0 && h == kFirstStep * settle_time) {
      problem.jacobian();
      problem.check_trim_structure(false);
    }
    RestSolver solver(problem, "during the trimmed settle");
    const RestSolver::Outcome outcome = solver.solve();
    report.iterations += outcome.iterations;
    report.residual_norm = outcome.residual_norm;
    if (outcome.flag < 0) {
      if (h / kStepGrowth >= kSmallestStep * settle_time) {
        h /= kStepGrowth;
        continue;
      }
      throw SimulationError(fmt::format(
          "trim: the trimmed settle of `start: settle` failed (KINSOL flag {}) at pseudo-time "
          "step {} of {:.3g} s, scaled residual {:.3g}{}{}\nhint: check that the targets can be "
          "reached by the unknowns (a target a trim unknown cannot move, values beyond an end "
          "stop) and that the model comes to rest without the trim",
          outcome.flag, report.steps + 1, h, outcome.residual_norm, trim_state(problem),
          outcome.kinsol_message.empty() ? "" : "\n  KINSOL: " + outcome.kinsol_message));
    }
    ++report.steps;
    double change = 0.0;
    for (int i : checked) {
      change = std::max(change, std::fabs(problem.y()[i] - previous[i]) / system.nominal()[i]);
    }
    for (std::size_t k = 0; k < theta.size(); ++k) {
      change =
          std::max(change, std::fabs(problem.theta()[k] - theta[k]) / problem.theta_nominal()[k]);
    }
    const bool switched = switch_contradicted_modes(system, t0, problem.y(), problem.yp());
    previous = problem.y();
    theta = problem.theta();
    const bool full_step = h >= settle_time;
    at_rest = full_step && !switched &&
              (change <= kRestChange || change >= kSlowModeRatio * last_full_change);
    if (full_step) last_full_change = switched ? kInfinity : change;
    h = std::min(h * kStepGrowth, settle_time);
  }
  y = previous;
  report.trimmed = trimmed_values(system.model(), theta);
  system.set_trimmed(report.trimmed);
  return report;
}

}  // namespace

EquilibriumReport solve_trimmed_rest(System& system, double t0, double settle_time,
                                     double settle_damping, std::vector<double>& y) {
  return reporting_errors("trim",
                          [&] { return trimmed_rest(system, t0, settle_time, settle_damping, y); });
}

}  // namespace hpsim
