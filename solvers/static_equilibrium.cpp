#include "solvers/static_equilibrium.hpp"

#include <fmt/format.h>
#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>

#include "solvers/simulator.hpp"

namespace hpsim {

namespace {

struct Problem {
  System* system = nullptr;
  double t0 = 0.0;
  std::vector<double> y, yp, residual, jacobian_values;
  std::vector<int> free_vars;  // unknowns the solve changes
  std::vector<int> rows;       // equations it satisfies
  std::vector<int> row_of;     // global row -> index in rows, or -1
};

void load_unknowns(Problem& problem, N_Vector u) {
  const double* values = N_VGetArrayPointer(u);
  for (std::size_t k = 0; k < problem.free_vars.size(); ++k)
    problem.y[problem.free_vars[k]] = values[k];
}

int equilibrium_residual(N_Vector u, N_Vector f, void* user) {
  auto& problem = *static_cast<Problem*>(user);
  load_unknowns(problem, u);
  if (!problem.system->residual(problem.t0, problem.y.data(), problem.yp.data(),
                                problem.residual.data())) {
    return 1;  // recoverable: KINSOL shortens the step
  }
  double* out = N_VGetArrayPointer(f);
  for (std::size_t k = 0; k < problem.rows.size(); ++k) out[k] = problem.residual[problem.rows[k]];
  return 0;
}

// dF/dy of the whole system at the current unknowns, into problem.jacobian_values.
void evaluate_jacobian(Problem& problem, N_Vector u) {
  load_unknowns(problem, u);
  problem.system->jacobian(problem.t0, problem.y.data(), problem.yp.data(), 0.0,
                           problem.jacobian_values.data());
}

int equilibrium_jacobian(N_Vector u, N_Vector, SUNMatrix jacobian, void* user, N_Vector, N_Vector) {
  auto& problem = *static_cast<Problem*>(user);
  evaluate_jacobian(problem, u);
  System& system = *problem.system;
  SUNMatZero(jacobian);
  for (std::size_t k = 0; k < problem.free_vars.size(); ++k) {
    const int col = problem.free_vars[k];
    sunrealtype* column = SUNDenseMatrix_Column(jacobian, static_cast<sunindextype>(k));
    for (auto entry = system.column_starts()[col]; entry < system.column_starts()[col + 1];
         ++entry) {
      const int row = problem.row_of[system.row_indices()[entry]];
      if (row >= 0) column[row] = problem.jacobian_values[entry];
    }
  }
  return 0;
}

}  // namespace

EquilibriumReport solve_static_equilibrium(System& system, double t0, std::vector<double>& y) {
  Problem problem;
  problem.system = &system;
  problem.t0 = t0;
  problem.y = y;
  const int n = system.size();
  problem.yp.assign(n, 0.0);
  problem.residual.assign(n, 0.0);
  problem.jacobian_values.assign(system.nonzeros(), 0.0);
  problem.row_of.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    const bool differential = system.differential()[i] > 0.5;
    if (!differential || system.free_at_rest(i)) problem.free_vars.push_back(i);
    const bool mechanical_net =
        i < system.num_nets() && (system.net_domain(i) == Domain::kTranslational ||
                                  system.net_domain(i) == Domain::kRotational);
    if (!differential || mechanical_net || system.kinetic(i)) {
      problem.row_of[i] = static_cast<int>(problem.rows.size());
      problem.rows.push_back(i);
    }
  }
  EquilibriumReport report;
  report.unknowns = static_cast<int>(problem.free_vars.size());
  if (problem.free_vars.size() != problem.rows.size()) {
    throw SimulationError(fmt::format(
        "static equilibrium: {} unknowns are free (deflections and algebraic unknowns) but {} "
        "equations must hold (force balances and algebraic equations)\nhint: every mass needs a "
        "spring (or a tyre) whose deflection carries its load; positions and pressures are held "
        "at their start values",
        problem.free_vars.size(), problem.rows.size()));
  }
  if (problem.free_vars.empty()) return report;

  const auto m = static_cast<sunindextype>(problem.free_vars.size());
  SUNContext context = nullptr;
  SUNContext_Create(nullptr, &context);
  N_Vector u = N_VNew_Serial(m, context);
  N_Vector u_scale = N_VNew_Serial(m, context);
  N_Vector f_scale = N_VNew_Serial(m, context);
  for (sunindextype k = 0; k < m; ++k) {
    N_VGetArrayPointer(u)[k] = y[problem.free_vars[k]];
    N_VGetArrayPointer(u_scale)[k] = 1.0 / system.nominal()[problem.free_vars[k]];
  }
  // Scale each equation by its sensitivity to a nominal change of the unknowns, so the
  // tolerance means "balanced to 1e-10 of what a nominal deflection would change".
  evaluate_jacobian(problem, u);
  std::vector<double> row_scale(problem.rows.size(), 0.0);
  for (std::size_t k = 0; k < problem.free_vars.size(); ++k) {
    const int col = problem.free_vars[k];
    for (auto entry = system.column_starts()[col]; entry < system.column_starts()[col + 1];
         ++entry) {
      const int row = problem.row_of[system.row_indices()[entry]];
      if (row >= 0) {
        row_scale[row] = std::max(
            row_scale[row], std::fabs(problem.jacobian_values[entry]) * system.nominal()[col]);
      }
    }
  }
  for (sunindextype k = 0; k < m; ++k) {
    N_VGetArrayPointer(f_scale)[k] = row_scale[k] > 0 ? 1.0 / row_scale[k] : 1.0;
  }
  SUNMatrix matrix = SUNDenseMatrix(m, m, context);
  SUNLinearSolver solver = SUNLinSol_Dense(u, matrix, context);
  void* kinsol = KINCreate(context);
  KINInit(kinsol, equilibrium_residual, u);
  KINSetUserData(kinsol, &problem);
  KINSetLinearSolver(kinsol, solver, matrix);
  KINSetJacFn(kinsol, equilibrium_jacobian);
  KINSetFuncNormTol(kinsol, 1e-10);
  KINSetScaledStepTol(kinsol, 1e-13);
  KINSetNumMaxIters(kinsol, 200);
  // Deflections at rest can be many nominals from a zero start: let Newton take them.
  KINSetMaxNewtonStep(kinsol, 1e8);
  KINSetMaxSetupCalls(kinsol, 1);  // a fresh Jacobian every iteration: models are small
  const int flag = KINSol(kinsol, u, KIN_LINESEARCH, u_scale, f_scale);
  KINGetNumNonlinSolvIters(kinsol, &report.iterations);
  KINGetFuncNorm(kinsol, &report.residual_norm);
  load_unknowns(problem, u);
  KINFree(&kinsol);
  SUNLinSolFree(solver);
  SUNMatDestroy(matrix);
  N_VDestroy(u);
  N_VDestroy(u_scale);
  N_VDestroy(f_scale);
  SUNContext_Free(&context);
  if (flag < 0) {
    throw SimulationError(fmt::format(
        "static equilibrium not found (KINSOL flag {}) after {} iterations, scaled residual {:.3g}"
        "\nhint: check the loads against the springs' stiffness and the tyres' contact; a model "
        "whose start values are far from rest can start with `start: given` instead",
        flag, report.iterations, report.residual_norm));
  }
  for (int var : problem.free_vars) y[var] = problem.y[var];
  return report;
}

}  // namespace hpsim
