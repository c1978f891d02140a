#include "solvers/static_equilibrium.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <set>

#include "framework/assembly/trim.hpp"
#include "framework/core/interruption.hpp"
#include "solvers/linearize.hpp"
#include "solvers/serial_vector.hpp"
#include "solvers/simulator.hpp"

namespace hpsim {

namespace {

// Systems up to this size are solved with dense LU: below it KLU's overhead dominates.
constexpr std::size_t kDenseThreshold = 12;
// The diagnosis of an unsupported degree of freedom is dense: skipped above this size.
constexpr std::size_t kLargestDiagnosed = 3000;
// A trim unknown's Jacobian column: a forward difference over this much of its magnitude.
constexpr double kTrimDifference = 1e-7;
// An observable target's row: central differences over this much of each unknown's nominal.
constexpr double kObservableDifference = 1e-6;
// Marks a held signal's own entry in its row (see RestProblem::build_pattern).
constexpr std::int64_t kHeldDiagonal = -2;

// A trim target as the solve reads it.
struct Target {
  const TrimTarget* spec = nullptr;
  int unknown = -1;           // the state or net it reads; -1 for an observable
  std::vector<int> unknowns;  // an observable's: its component's unknowns
};

// One KINSOL solve of the equations `rows` for the unknowns `free_vars` (the rest held at
// `y`), with the trim's unknowns and targets added and its held signals at their values:
// at rest (y' = 0) for the static solve, or one implicit Euler step y' = (y - y_previous) / h
// of the trimmed settle.
class RestProblem {
 public:
  RestProblem(System& system, double t0, std::vector<int> free_vars, std::vector<int> rows,
              TrimParameters* trim)
      : system_(system),
        t0_(t0),
        free_vars_(std::move(free_vars)),
        rows_(std::move(rows)),
        trim_(trim),
        num_state_(free_vars_.size()) {
    const int n = system.size();
    y_ = system.start_y();
    yp_.assign(n, 0.0);
    residual_.assign(n, 0.0);
    row_of_.assign(n, -1);
    for (std::size_t k = 0; k < rows_.size(); ++k) row_of_[rows_[k]] = static_cast<int>(k);
    if (trim_ != nullptr) {
      theta_ = trim_->start_values();
      for (double value : theta_) theta_nominal_.push_back(value != 0.0 ? std::fabs(value) : 1.0);
      for (const TrimTarget& spec : system.model().trim.targets) {
        Target target{&spec, system.output_unknown(spec.source), {}};
        if (spec.source.source == OutputSource::kObservable) {
          target.unknowns = system.component_unknowns(spec.source.component);
        }
        targets_.push_back(std::move(target));
      }
      held_.assign(n, false);
      for (const TrimHold& hold : system.model().trim.holds) {
        const int net = system.output_unknown(hold.source);
        held_[net] = true;
        held_values_.emplace_back(net, hold.value);
      }
    }
  }

  const System& system() const { return system_; }
  std::size_t size() const { return free_vars_.size() + theta_.size(); }
  std::size_t num_rows() const { return rows_.size() + targets_.size(); }
  const std::vector<int>& free_vars() const { return free_vars_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& yp() const { return yp_; }
  const std::vector<double>& theta() const { return theta_; }
  const std::vector<double>& theta_nominal() const { return theta_nominal_; }

  // The held values and, for a step, the state it starts from and its length.
  void set_state(const std::vector<double>& y) { y_ = y; }
  void set_step(double h, const std::vector<double>& previous) {
    cj_ = 1.0 / h;
    previous_ = previous;
  }
  void set_theta(const std::vector<double>& theta) { theta_ = theta; }

  // The unknowns now, in KINSOL's order: the free ones, then the trim's.
  void pack(double* u) const {
    for (std::size_t k = 0; k < num_state_; ++k) u[k] = y_[free_vars_[k]];
    for (std::size_t k = 0; k < theta_.size(); ++k) u[num_state_ + k] = theta_[k];
  }
  void unpack(const double* u) {
    for (std::size_t k = 0; k < num_state_; ++k) y_[free_vars_[k]] = u[k];
    for (std::size_t k = 0; k < theta_.size(); ++k) theta_[k] = u[num_state_ + k];
    apply_trim();
    update_rates();
  }

  // The equations at the unknowns last unpacked; false if a component gave a non-finite value.
  bool evaluate(double* out) {
    if (!system_.residual(t0_, y_.data(), yp_.data(), residual_.data())) return false;
    // A held signal's driver equation gives way to its value.
    for (const auto& [net, value] : held_values_) residual_[net] = y_[net] - value;
    for (std::size_t k = 0; k < rows_.size(); ++k) out[k] = residual_[rows_[k]];
    for (std::size_t t = 0; t < targets_.size(); ++t)
      out[rows_.size() + t] = target_value(targets_[t]) - targets_[t].spec->value;
    return true;
  }

  // The Jacobian at the unknowns last unpacked, in compressed sparse columns.
  void jacobian() {
    system_.jacobian(t0_, y_.data(), yp_.data(), cj_, system_values_);
    if (pattern_version_ != system_.pattern_version()) build_pattern();
    values_.assign(row_indices_.size(), 0.0);
    for (std::size_t k = 0; k < source_.size(); ++k) {
      if (source_[k] >= 0) values_[k] = system_values_[source_[k]];
      if (source_[k] == kHeldDiagonal) values_[k] = 1.0;
    }
    target_entries();
    trim_columns();
  }

  const std::vector<sunindextype>& column_starts() const { return column_starts_; }
  const std::vector<sunindextype>& row_indices() const { return row_indices_; }
  const std::vector<double>& values() const { return values_; }
  int pattern_version() const { return pattern_version_; }

  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(num_rows()),
                                                   static_cast<Eigen::Index>(size()));
    for (std::size_t col = 0; col + 1 < column_starts_.size(); ++col) {
      for (auto k = column_starts_[col]; k < column_starts_[col + 1]; ++k)
        matrix(row_indices_[k], static_cast<Eigen::Index>(col)) = values_[k];
    }
    return matrix;
  }

  // What row `row` of the solved equations is, for messages.
  std::string row_name(std::size_t row) const {
    if (row >= rows_.size())
      return fmt::format("trim target '{}'", targets_[row - rows_.size()].spec->name);
    const int unknown = rows_[row];
    const std::string owner = system_.variable_owner(unknown);
    return fmt::format("'{}'{}", system_.variable_name(unknown),
                       owner.empty() ? "" : " (component '" + owner + "')");
  }

  // Each equation's sensitivity to a nominal change of the unknowns: how far from zero a
  // balanced equation may be (see the KINSOL tolerance below).
  std::vector<double> row_scales() const {
    std::vector<double> scale(num_rows(), 0.0);
    for (std::size_t col = 0; col + 1 < column_starts_.size(); ++col) {
      const double nominal =
          col < num_state_ ? system_.nominal()[free_vars_[col]] : theta_nominal_[col - num_state_];
      for (auto k = column_starts_[col]; k < column_starts_[col + 1]; ++k) {
        scale[row_indices_[k]] = std::max(scale[row_indices_[k]], std::fabs(values_[k]) * nominal);
      }
    }
    return scale;
  }

  // Refuses targets nothing solved can move and unknowns that move nothing solved.
  void check_trim_structure(bool static_solve) const {
    for (std::size_t t = 0; t < targets_.size(); ++t) {
      bool reached = false;
      for (std::size_t col = 0; col + 1 < column_starts_.size() && !reached; ++col) {
        for (auto k = column_starts_[col]; k < column_starts_[col + 1]; ++k) {
          if (row_indices_[k] == static_cast<sunindextype>(rows_.size() + t)) reached = true;
        }
      }
      if (reached) continue;
      const TrimTarget& spec = *targets_[t].spec;
      throw SimulationError(fmt::format(
          "{}: trim target '{}': nothing the solve may change moves it{}",
          spec.location.to_string(), spec.name,
          static_solve
              ? "; with `start: equilibrium` positions, velocities, pressures and gas states "
                "keep their start values, so a target must be a deflection (a spring's "
                "extension, a tyre's compression), an algebraic unknown or an observable of "
                "them; with `start: settle` positions move too"
              : ""));
    }
    for (std::size_t k = 0; k < theta_.size(); ++k) {
      const auto col = num_state_ + k;
      if (column_starts_[col + 1] > column_starts_[col]) continue;
      const TrimUnknown& unknown = system_.model().trim.unknowns[k];
      throw SimulationError(
          fmt::format("{}: trim unknown '{}' acts only on equations the static solve leaves out (a "
                      "hydraulic circuit's balances with `start: equilibrium`)",
                      unknown.location.to_string(), unknown.name));
    }
  }

 private:
  void apply_trim() {
    if (trim_ != nullptr) trim_->apply(system_, theta_);
  }

  void update_rates() {
    if (cj_ == 0.0) return;
    for (std::size_t i = 0; i < y_.size(); ++i) yp_[i] = cj_ * (y_[i] - previous_[i]);
  }

  double target_value(const Target& target) {
    if (target.unknown >= 0) return y_[target.unknown];
    return system_.output_value(target.spec->source, t0_, y_.data(), yp_.data());
  }

  // Rows: the system's solved rows in order, then the targets; within each column the
  // system's entries come first, so every column's rows are sorted.
  void build_pattern() {
    pattern_version_ = system_.pattern_version();
    column_starts_.assign(1, 0);
    row_indices_.clear();
    source_.clear();
    const auto& starts = system_.column_starts();
    const auto& indices = system_.row_indices();
    for (std::size_t col = 0; col < num_state_; ++col) {
      const int var = free_vars_[col];
      for (auto entry = starts[var]; entry < starts[var + 1]; ++entry) {
        const int row = row_of_[indices[entry]];
        if (row < 0) continue;
        const bool held_row = !held_.empty() && held_[indices[entry]];
        if (held_row && indices[entry] != var) continue;
        row_indices_.push_back(row);
        source_.push_back(held_row ? kHeldDiagonal : entry);
      }
      for (std::size_t t = 0; t < targets_.size(); ++t) {
        const Target& target = targets_[t];
        const bool reads = target.unknown >= 0
                               ? target.unknown == var
                               : std::find(target.unknowns.begin(), target.unknowns.end(), var) !=
                                     target.unknowns.end();
        if (!reads) continue;
        row_indices_.push_back(static_cast<sunindextype>(rows_.size() + t));
        source_.push_back(-1);
      }
      column_starts_.push_back(static_cast<sunindextype>(row_indices_.size()));
    }
    for (std::size_t k = 0; k < theta_.size(); ++k) {
      std::set<int> reached_rows;
      std::set<int> reached_components;
      for (int c : trim_->components_of(k)) {
        reached_components.insert(c);
        for (int row : system_.component_rows(c)) {
          if (row_of_[row] >= 0) reached_rows.insert(row_of_[row]);
        }
      }
      for (std::size_t t = 0; t < targets_.size(); ++t) {
        if (targets_[t].unknown < 0 &&
            reached_components.count(targets_[t].spec->source.component) > 0) {
          reached_rows.insert(static_cast<int>(rows_.size() + t));
        }
      }
      for (int row : reached_rows) {
        row_indices_.push_back(row);
        source_.push_back(-1);
      }
      column_starts_.push_back(static_cast<sunindextype>(row_indices_.size()));
    }
  }

  // d(target)/d(unknown) for the targets' rows in the free columns.
  void target_entries() {
    for (std::size_t col = 0; col < num_state_; ++col) {
      const int var = free_vars_[col];
      for (auto k = column_starts_[col]; k < column_starts_[col + 1]; ++k) {
        if (row_indices_[k] < static_cast<sunindextype>(rows_.size())) continue;
        const Target& target = targets_[row_indices_[k] - rows_.size()];
        if (target.unknown >= 0) {
          values_[k] = 1.0;
          continue;
        }
        const double step = kObservableDifference * system_.nominal()[var];
        const double held = y_[var];
        const double rate = yp_[var];
        const auto value_at = [&](double value) {
          y_[var] = value;
          if (cj_ != 0.0) yp_[var] = cj_ * (value - previous_[var]);
          return target_value(target);
        };
        const double up = value_at(held + step);
        const double down = value_at(held - step);
        y_[var] = held;
        yp_[var] = rate;
        values_[k] = (up - down) / (2.0 * step);
      }
    }
  }

  // The trim unknowns' columns, by forward differences of the equations.
  void trim_columns() {
    if (theta_.empty()) return;
    std::vector<double> base(num_rows()), moved(num_rows());
    if (!evaluate(base.data())) throw_non_finite();
    for (std::size_t k = 0; k < theta_.size(); ++k) {
      const std::size_t col = num_state_ + k;
      const double held = theta_[k];
      const double step = kTrimDifference * theta_nominal_[k];
      theta_[k] = held + step;
      apply_trim();
      const bool finite = evaluate(moved.data());
      theta_[k] = held;
      apply_trim();
      if (!finite) throw_non_finite();
      for (auto entry = column_starts_[col]; entry < column_starts_[col + 1]; ++entry) {
        const auto row = static_cast<std::size_t>(row_indices_[entry]);
        values_[entry] = (moved[row] - base[row]) / step;
      }
    }
  }

  [[noreturn]] void throw_non_finite() const {
    const auto& culprit = system_.first_non_finite();
    throw SimulationError(fmt::format(
        "trim: a non-finite residual with the trim unknowns moved{}",
        culprit ? fmt::format(" (component '{}', {})", culprit->component, culprit->row) : ""));
  }

  System& system_;
  double t0_;
  std::vector<int> free_vars_, rows_;
  TrimParameters* trim_;
  std::size_t num_state_;
  double cj_ = 0.0;
  std::vector<double> y_, yp_, previous_, residual_, system_values_;
  std::vector<int> row_of_;
  std::vector<double> theta_, theta_nominal_;
  std::vector<Target> targets_;
  std::vector<bool> held_;                           // per unknown: a signal the trim holds
  std::vector<std::pair<int, double>> held_values_;  // its net and value
  int pattern_version_ = -1;
  std::vector<sunindextype> column_starts_, row_indices_;
  // The system's entry behind each; -1: added here; kHeldDiagonal: a held signal's 1.
  std::vector<std::int64_t> source_;
  std::vector<double> values_;
};

// KINSOL on a RestProblem: the callbacks, the scaling, the linear solver.
class RestSolver {
 public:
  RestSolver(RestProblem& problem, const char* stage) : problem_(problem), stage_(stage) {}

  struct Outcome {
    int flag = 0;
    long iterations = 0;
    double residual_norm = 0.0;
    std::string kinsol_message;
  };

  // Solves from the problem's current unknowns; leaves them at the last iterate.
  Outcome solve() {
    const auto m = static_cast<sunindextype>(problem_.size());
    SUNContext context = nullptr;
    SUNContext_Create(nullptr, &context);
    const std::unique_ptr<std::remove_pointer_t<SUNContext>, void (*)(SUNContext)> context_owner(
        context, [](SUNContext c) { SUNContext_Free(&c); });
    const auto vector = [&] {
      return std::unique_ptr<std::remove_pointer_t<N_Vector>, void (*)(N_Vector)>(
          new_serial_vector(m, context), N_VDestroy);
    };
    const auto u_owner = vector(), u_scale_owner = vector(), f_scale_owner = vector();
    N_Vector u = u_owner.get(), u_scale = u_scale_owner.get(), f_scale = f_scale_owner.get();
    problem_.pack(N_VGetArrayPointer(u));
    const System& system = problem_.system();
    for (std::size_t k = 0; k < problem_.free_vars().size(); ++k)
      N_VGetArrayPointer(u_scale)[k] = 1.0 / system.nominal()[problem_.free_vars()[k]];
    for (std::size_t k = 0; k < problem_.theta().size(); ++k)
      N_VGetArrayPointer(u_scale)[problem_.free_vars().size() + k] =
          1.0 / problem_.theta_nominal()[k];
    // Each equation scaled by its sensitivity to a nominal change of the unknowns, so the
    // tolerance means "balanced to 1e-10 of what a nominal change would unbalance".
    problem_.unpack(N_VGetArrayPointer(u));
    problem_.jacobian();
    const std::vector<double> row_scale = problem_.row_scales();
    for (sunindextype k = 0; k < m; ++k)
      N_VGetArrayPointer(f_scale)[k] = row_scale[k] > 0 ? 1.0 / row_scale[k] : 1.0;
    const bool sparse = problem_.size() > kDenseThreshold;
    const std::unique_ptr<std::remove_pointer_t<SUNMatrix>, void (*)(SUNMatrix)> matrix(
        sparse ? SUNSparseMatrix(m, m, static_cast<sunindextype>(problem_.row_indices().size()),
                                 CSC_MAT, context)
               : SUNDenseMatrix(m, m, context),
        SUNMatDestroy);
    const std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, int (*)(SUNLinearSolver)> solver(
        sparse ? SUNLinSol_KLU(u, matrix.get(), context)
               : SUNLinSol_Dense(u, matrix.get(), context),
        SUNLinSolFree);
    sparse_solver_ = sparse ? solver.get() : nullptr;
    matrix_pattern_ = problem_.pattern_version();
    const std::unique_ptr<void, void (*)(void*)> kinsol(KINCreate(context),
                                                        [](void* memory) { KINFree(&memory); });
    KINSetErrHandlerFn(kinsol.get(), error_handler, this);
    KINInit(kinsol.get(), residual_callback, u);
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
    outcome.flag = KINSol(kinsol.get(), u, KIN_LINESEARCH, u_scale, f_scale);
    if (exception_) std::rethrow_exception(exception_);
    KINGetNumNonlinSolvIters(kinsol.get(), &outcome.iterations);
    KINGetFuncNorm(kinsol.get(), &outcome.residual_norm);
    problem_.unpack(N_VGetArrayPointer(u));
    outcome.kinsol_message = last_message_;
    return outcome;
  }

 private:
  // KINSOL is C: whatever a component throws is kept here and rethrown after KINSol returns.
  static int residual_callback(N_Vector u, N_Vector f, void* user) {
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

  static int jacobian_callback(N_Vector u, N_Vector, SUNMatrix jacobian, void* user, N_Vector,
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
  static void error_handler(int /*code*/, const char* module, const char* function, char* message,
                            void* user) {
    static_cast<RestSolver*>(user)->last_message_ =
        fmt::format("{} ({} in {})", message, function, module);
  }

  RestProblem& problem_;
  const char* stage_;
  std::exception_ptr exception_;
  std::string last_message_;
  SUNLinearSolver sparse_solver_ = nullptr;
  int matrix_pattern_ = -1;
};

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

std::vector<TrimmedValue> trimmed_values(const Model& model, const std::vector<double>& theta) {
  std::vector<TrimmedValue> values;
  for (std::size_t k = 0; k < theta.size(); ++k) {
    values.push_back(
        TrimmedValue{model.trim.unknowns[k].name, theta[k], model.trim.unknowns[k].unit});
  }
  return values;
}

// "\n  trim unknowns: a = 0.1 m, ...; targets: body.pitch = 0.01 rad (wanted 0 rad), ..."
std::string trim_state(RestProblem& problem) {
  const Model& model = problem.system().model();
  if (model.trim.empty()) return "";
  std::vector<std::string> unknowns, targets;
  for (const TrimmedValue& value : trimmed_values(model, problem.theta()))
    unknowns.push_back(fmt::format("{} = {:.6g} {}", value.name, value.value, value.unit));
  std::vector<double> equations(problem.num_rows());
  const std::size_t first_target = problem.num_rows() - model.trim.targets.size();
  if (problem.evaluate(equations.data())) {
    for (std::size_t t = 0; t < model.trim.targets.size(); ++t) {
      const TrimTarget& target = model.trim.targets[t];
      targets.push_back(fmt::format("{} = {:.6g} {} (wanted {:.6g})", target.name,
                                    target.value + equations[first_target + t], target.source.unit,
                                    target.value));
    }
  }
  return fmt::format("\n  trim unknowns at the last iterate: {}{}", fmt::join(unknowns, ", "),
                     targets.empty() ? "" : fmt::format("; targets: {}", fmt::join(targets, ", ")));
}

// Runs `solve`, with what components and a trim's rebuilt components throw made a
// SimulationError that says where it happened.
template <class Solve>
EquilibriumReport reporting_errors(const char* stage, Solve solve) {
  try {
    return solve();
  } catch (const ComponentError& error) {
    throw SimulationError(fmt::format("{}: {}", stage, error.what()));
  } catch (const ModelError& error) {
    throw SimulationError(
        fmt::format("{}: the trim gave a component values it refuses: {}", stage, error.what()));
  }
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

EquilibriumReport solve_static_equilibrium(System& system, double t0, std::vector<double>& y) {
  return reporting_errors("static equilibrium", [&] { return static_solve(system, t0, y); });
}

EquilibriumReport solve_trimmed_rest(System& system, double t0, double settle_time,
                                     double settle_damping, std::vector<double>& y) {
  return reporting_errors("trim",
                          [&] { return trimmed_rest(system, t0, settle_time, settle_damping, y); });
}

}  // namespace hpsim
