#include "solvers/rest_solver.hpp"

#include <fmt/format.h>
#include <kinsol/kinsol.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>

#include "framework/core/interruption.hpp"
#include "solvers/serial_vector.hpp"
#include "solvers/sundials_handles.hpp"

namespace hpsim::solvers_detail {

namespace {

// Systems up to this size are solved with dense LU: below it KLU's overhead dominates.
constexpr std::size_t kDenseThreshold = 12;

}  // namespace

RestSolver::Outcome RestSolver::solve() {
  const auto m = static_cast<sunindextype>(problem_.size());
  // Declared in the order that destroys KINSOL first and the context last.
  UniqueContext context;
  create_context(context);
  const UniqueVector u(new_serial_vector(m, context.get()));
  const UniqueVector u_scale(new_serial_vector(m, context.get()));
  const UniqueVector f_scale(new_serial_vector(m, context.get()));
  problem_.pack(N_VGetArrayPointer(u.get()));
  const System& system = problem_.system();
  for (std::size_t k = 0; k < problem_.free_vars().size(); ++k)
    N_VGetArrayPointer(u_scale.get())[k] = 1.0 / system.nominal()[problem_.free_vars()[k]];
  for (std::size_t k = 0; k < problem_.theta().size(); ++k)
    N_VGetArrayPointer(u_scale.get())[problem_.free_vars().size() + k] =
        1.0 / problem_.theta_nominal()[k];
  // Each equation scaled by its sensitivity to a nominal change of the unknowns, so the
  // tolerance means "balanced to 1e-10 of what a nominal change would unbalance".
  problem_.unpack(N_VGetArrayPointer(u.get()));
  problem_.jacobian();
  const std::vector<double> row_scale = problem_.row_scales();
  for (sunindextype k = 0; k < m; ++k)
    N_VGetArrayPointer(f_scale.get())[k] = row_scale[k] > 0 ? 1.0 / row_scale[k] : 1.0;
  const bool sparse = problem_.size() > kDenseThreshold;
  const UniqueMatrix matrix(
      sparse ? SUNSparseMatrix(m, m, static_cast<sunindextype>(problem_.row_indices().size()),
                               CSC_MAT, context.get())
             : SUNDenseMatrix(m, m, context.get()));
  const UniqueLinearSolver solver(sparse ? SUNLinSol_KLU(u.get(), matrix.get(), context.get())
                                         : SUNLinSol_Dense(u.get(), matrix.get(), context.get()));
  sparse_solver_ = sparse ? solver.get() : nullptr;
  matrix_pattern_ = problem_.pattern_version();
  const UniqueKinsolMemory kinsol(KINCreate(context.get()));
  KINSetErrHandlerFn(kinsol.get(), error_handler, this);
  KINInit(kinsol.get(), residual_callback, u.get());
  KINSetUserData(kinsol.get(), this);
  KINSetLinearSolver(kinsol.get(), solver.get(), matrix.get());
  KINSetJacFn(kinsol.get(), jacobian_callback);
  KINSetFuncNormTol(kinsol.get(), 1e-10);
  KINSetScaledStepTol(kinsol.get(), 1e-13);
  KINSetNumMaxIters(kinsol.get(), 200);
  // Deflections at rest can be many nominals from a zero start: let Newton take them.
  KINSetMaxNewtonStep(kinsol.get(), 1e8);
  KINSetMaxSetupCalls(kinsol.get(), 1);  // a fresh Jacobian every iteration
  Outcome outcome;
  outcome.flag = KINSol(kinsol.get(), u.get(), KIN_LINESEARCH, u_scale.get(), f_scale.get());
  if (exception_) std::rethrow_exception(exception_);
  KINGetNumNonlinSolvIters(kinsol.get(), &outcome.iterations);
  KINGetFuncNorm(kinsol.get(), &outcome.residual_norm);
  problem_.unpack(N_VGetArrayPointer(u.get()));
  outcome.kinsol_message = last_message_;
  return outcome;
}

// KINSOL is C: whatever a component throws is kept here and rethrown after KINSol returns.
int RestSolver::residual_callback(N_Vector u, N_Vector f, void* user) {
  auto& self = *static_cast<RestSolver*>(user);
  try {
    throw_if_interrupted(self.stage_);
    self.problem_.unpack(N_VGetArrayPointer(u));
    return self.problem_.evaluate(N_VGetArrayPointer(f)) ? 0 : 1;  // 1: KINSOL shortens the step
  } catch (...) {
    self.exception_ = std::current_exception();
    return -1;
  }
}

int RestSolver::jacobian_callback(N_Vector u, N_Vector, SUNMatrix jacobian, void* user, N_Vector,
                                  N_Vector) {
  auto& self = *static_cast<RestSolver*>(user);
  try {
    throw_if_interrupted(self.stage_);
    self.problem_.unpack(N_VGetArrayPointer(u));
    self.problem_.jacobian();
    const auto& starts = self.problem_.column_starts();
    const auto& rows = self.problem_.row_indices();
    const auto& values = self.problem_.values();
    if (SUNMatGetID(jacobian) == SUNMATRIX_SPARSE) {
      if (self.matrix_pattern_ != self.problem_.pattern_version()) {
        const auto nonzeros = static_cast<sunindextype>(rows.size());
        if (SUNSparseMatrix_Reallocate(jacobian, nonzeros) != 0) return -1;
        SUNLinSol_KLUReInit(self.sparse_solver_, jacobian, nonzeros, SUNKLU_REINIT_PARTIAL);
        self.matrix_pattern_ = self.problem_.pattern_version();
      }
      std::copy(starts.begin(), starts.end(), SM_INDEXPTRS_S(jacobian));
      std::copy(rows.begin(), rows.end(), SM_INDEXVALS_S(jacobian));
      std::copy(values.begin(), values.end(), SM_DATA_S(jacobian));
      return 0;
    }
    SUNMatZero(jacobian);
    for (std::size_t col = 0; col + 1 < starts.size(); ++col) {
      sunrealtype* column = SUNDenseMatrix_Column(jacobian, static_cast<sunindextype>(col));
      for (auto k = starts[col]; k < starts[col + 1]; ++k) column[rows[k]] = values[k];
    }
    return 0;
  } catch (...) {
    self.exception_ = std::current_exception();
    return -1;
  }
}

// KINSOL's messages go into the error hpsim reports, not to stderr.
void RestSolver::error_handler(int /*code*/, const char* module, const char* function,
                               char* message, void* user) {
  static_cast<RestSolver*>(user)->last_message_ =
      fmt::format("{} ({} in {})", message, function, module);
}

}  // namespace hpsim::solvers_detail
