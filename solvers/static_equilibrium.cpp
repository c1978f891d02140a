#include "solvers/static_equilibrium.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <optional>
#include <string>
#include <vector>

#include "framework/assembly/trim.hpp"
#include "solvers/linearize.hpp"
#include "solvers/rest_problem.hpp"
#include "solvers/rest_solver.hpp"
#include "solvers/simulator.hpp"

namespace hpsim {

namespace {

using solvers_detail::reporting_errors;
using solvers_detail::RestProblem;
using solvers_detail::RestSolver;
using solvers_detail::trim_state;
using solvers_detail::trimmed_values;

// The diagnosis of an unsupported degree of freedom is dense: skipped above this size.
constexpr std::size_t kLargestDiagnosed = 3000;

// The equations that cannot all hold (a degree of freedom nothing supports), as
// "'velocity at lower.p' (component ...)"; empty when none is found.
std::string unsupported_balances(RestProblem& problem) {
  if (problem.num_rows() > kLargestDiagnosed || problem.size() > kLargestDiagnosed) return "";
  problem.jacobian();
  std::vector<std::string> names;
  for (int row : dependent_rows(problem.dense(), 6))
    names.push_back(problem.row_name(static_cast<std::size_t>(row)));
  return fmt::format("{}", fmt::join(names, ", "));
}

EquilibriumReport static_solve(System& system, double t0, std::vector<double>& y) {
  std::vector<int> free_vars, rows;
  for (int i = 0; i < system.size(); ++i) {
    const bool differential = system.differential()[i] > 0.5;
    if (!differential || system.free_at_rest(i)) free_vars.push_back(i);
    const bool mechanical_net =
        i < system.num_nets() && (system.net_domain(i) == Domain::kTranslational ||
                                  system.net_domain(i) == Domain::kRotational);
    if (!differential || mechanical_net || system.kinetic(i)) rows.push_back(i);
  }
  std::optional<TrimParameters> trim;
  if (!system.model().trim.empty()) trim.emplace(system.model());
  const std::size_t num_free = free_vars.size(), num_rows = rows.size();
  RestProblem problem(system, t0, std::move(free_vars), std::move(rows), trim ? &*trim : nullptr);
  problem.set_state(y);
  std::vector<double> u(problem.size());
  problem.pack(u.data());
  problem.unpack(u.data());
  EquilibriumReport report;
  report.unknowns = static_cast<int>(problem.size());
  const std::string hint =
      "\nhint: every degree of freedom needs a spring (or a tyre) whose deflection carries its "
      "load, or a ground; positions and pressures are held at their start values. A vehicle "
      "free to roll along the road can start with `start: settle` instead";
  if (num_free != num_rows) {
    const std::string unsupported = unsupported_balances(problem);
    throw SimulationError(fmt::format(
        "static equilibrium: {} unknowns are free (deflections and algebraic unknowns) but {} "
        "equations must hold (force balances and algebraic equations){}{}",
        num_free, num_rows,
        unsupported.empty() ? "" : "; nothing the solve may change balances " + unsupported, hint));
  }
  if (problem.size() == 0) return report;
  if (trim) {
    problem.jacobian();
    problem.check_trim_structure(true);
  }
  RestSolver solver(problem, "during the static-equilibrium solve");
  const RestSolver::Outcome outcome = solver.solve();
  report.iterations = outcome.iterations;
  report.residual_norm = outcome.residual_norm;
  if (outcome.flag < 0) {
    const std::string unsupported = unsupported_balances(problem);
    throw SimulationError(fmt::format(
        "static equilibrium not found (KINSOL flag {}) after {} iterations, scaled residual {:.3g}"
        "{}{}{}\nhint: check the loads against the springs' stiffness and the tyres' contact; a "
        "model whose start values are far from rest can start with `start: given` or `start: "
        "settle` instead",
        outcome.flag, outcome.iterations, outcome.residual_norm,
        unsupported.empty() ? "" : "; nothing the solve may change balances " + unsupported,
        trim_state(problem),
        outcome.kinsol_message.empty() ? "" : "\n  KINSOL: " + outcome.kinsol_message));
  }
  y = problem.y();
  if (trim) {
    report.trimmed = trimmed_values(system.model(), problem.theta());
    system.set_trimmed(report.trimmed);
  }
  return report;
}

}  // namespace

EquilibriumReport solve_static_equilibrium(System& system, double t0, std::vector<double>& y) {
  return reporting_errors("static equilibrium", [&] { return static_solve(system, t0, y); });
}

}  // namespace hpsim
