#include "solvers/ida_callbacks.hpp"

#include <fmt/format.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>

#include "framework/core/interruption.hpp"
#include "solvers/simulator.hpp"

namespace hpsim::solvers_detail {

void EverNonzero::track(const System& system) {
  column_starts_ = system.column_starts();
  row_indices_ = system.row_indices();
  seen_.assign(row_indices_.size(), 0);
}

void EverNonzero::follow_growth(const System& system) {
  std::vector<char> moved(system.nonzeros(), 0);
  const auto& starts = system.column_starts();
  const auto& rows = system.row_indices();
  for (std::size_t col = 0; col + 1 < column_starts_.size(); ++col) {
    for (auto k = column_starts_[col]; k < column_starts_[col + 1]; ++k) {
      if (!seen_[k]) continue;
      const auto found =
          std::find(rows.begin() + starts[col], rows.begin() + starts[col + 1], row_indices_[k]);
      moved[found - rows.begin()] = 1;
    }
  }
  column_starts_ = starts;
  row_indices_ = rows;
  seen_ = std::move(moved);
}

void EverNonzero::record(const std::vector<double>& values) {
  for (std::size_t k = 0; k < values.size(); ++k) seen_[k] |= values[k] != 0.0 ? 1 : 0;
}

std::size_t EverNonzero::count() const { return std::count(seen_.begin(), seen_.end(), 1); }

void check_limits(const CallbackData& data, double t) {
  if (interruption_signal() != 0) throw_if_interrupted(fmt::format("at t = {:.9g} s", t));
  if (data.max_wall <= 0.0) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - data.wall_start).count();
  if (elapsed > data.max_wall) {
    throw SimulationError(
        fmt::format(
            "simulation stopped at t = {:.9g} s: wall-time limit of {:g} s reached\nhint: the step "
            "may have collapsed (see `hpsim run` statistics of a shorter run), or raise the limit "
            "(--max-wall, or the study's max_wall setting)",
            t, data.max_wall),
        t, {});
  }
}

int residual_callback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user) {
  auto* data = static_cast<CallbackData*>(user);
  try {
    // The interruption flag is read at every residual, so a large model whose residuals are
    // slow still stops at once; the clock only every 64, to keep it off the hot path.
    if (interruption_signal() != 0 || ++data->residuals % 64 == 0) check_limits(*data, t);
    const bool finite = data->system->residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
                                               N_VGetArrayPointer(r));
    return finite ? 0 : 1;  // 1: recoverable, IDA retries with a smaller step
  } catch (...) {
    data->exception = std::current_exception();
    return -1;
  }
}

int jacobian_callback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector /*r*/,
                      SUNMatrix jacobian, void* user, N_Vector, N_Vector, N_Vector) {
  auto* data = static_cast<CallbackData*>(user);
  System& system = *data->system;
  try {
    check_limits(*data, t);
    const bool finite =
        system.jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), cj, data->sparse_values);
    const bool grown = data->pattern_version != system.pattern_version();
    if (grown) {
      data->ever_nonzero.follow_growth(system);
      data->pattern_version = system.pattern_version();
    }
    data->ever_nonzero.record(data->sparse_values);
    if (data->sparse) {
      if (grown) {
        // A matrix of the new size, and a new symbolic analysis.
        const auto nonzeros = static_cast<sunindextype>(system.nonzeros());
        SUNLinSol_KLUReInit(data->solver, jacobian, nonzeros, SUNKLU_REINIT_FULL);
      }
      std::copy(system.column_starts().begin(), system.column_starts().end(),
                SM_INDEXPTRS_S(jacobian));
      std::copy(system.row_indices().begin(), system.row_indices().end(), SM_INDEXVALS_S(jacobian));
      std::copy(data->sparse_values.begin(), data->sparse_values.end(), SM_DATA_S(jacobian));
    } else {
      SUNMatZero(jacobian);
      const auto& starts = system.column_starts();
      const auto& rows = system.row_indices();
      for (int col = 0; col < system.size(); ++col) {
        sunrealtype* column = SUNDenseMatrix_Column(jacobian, col);
        for (auto k = starts[col]; k < starts[col + 1]; ++k)
          column[rows[k]] = data->sparse_values[k];
      }
    }
    return finite ? 0 : 1;  // 1: recoverable, as for a residual
  } catch (...) {
    data->exception = std::current_exception();
    return -1;
  }
}

int zero_crossing_callback(sunrealtype t, N_Vector y, N_Vector yp, sunrealtype* g, void* user) {
  auto* data = static_cast<CallbackData*>(user);
  try {
    data->system->zero_crossings(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), g);
    return 0;
  } catch (...) {
    data->exception = std::current_exception();
    return -1;
  }
}

void error_handler(int /*code*/, const char* module, const char* function, char* message,
                   void* user) {
  auto* data = static_cast<CallbackData*>(user);
  data->last_ida_message = fmt::format("{} ({} in {})", message, function, module);
}

}  // namespace hpsim::solvers_detail
