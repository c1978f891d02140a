#include "solvers/rest_problem.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace hpsim::solvers_detail {

namespace {

// A trim unknown's Jacobian column: a forward difference over this much of its magnitude.
constexpr double kTrimDifference = 1e-7;
// An observable target's row: central differences over this much of each unknown's nominal.
constexpr double kObservableDifference = 1e-6;
// Marks a held signal's own entry in its row (see RestProblem::build_pattern).
constexpr std::int64_t kHeldDiagonal = -2;

}  // namespace

RestProblem::RestProblem(System& system, double t0, std::vector<int> free_vars,
                         std::vector<int> rows, TrimParameters* trim)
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

void RestProblem::pack(double* u) const {
  for (std::size_t k = 0; k < num_state_; ++k) u[k] = y_[free_vars_[k]];
  for (std::size_t k = 0; k < theta_.size(); ++k) u[num_state_ + k] = theta_[k];
}

void RestProblem::unpack(const double* u) {
  for (std::size_t k = 0; k < num_state_; ++k) y_[free_vars_[k]] = u[k];
  for (std::size_t k = 0; k < theta_.size(); ++k) theta_[k] = u[num_state_ + k];
  apply_trim();
  update_rates();
}

bool RestProblem::evaluate(double* out) {
  if (!system_.residual(t0_, y_.data(), yp_.data(), residual_.data())) return false;
  // A held signal's driver equation gives way to its value.
  for (const auto& [net, value] : held_values_) residual_[net] = y_[net] - value;
  for (std::size_t k = 0; k < rows_.size(); ++k) out[k] = residual_[rows_[k]];
  for (std::size_t t = 0; t < targets_.size(); ++t)
    out[rows_.size() + t] = target_value(targets_[t]) - targets_[t].spec->value;
  return true;
}

void RestProblem::jacobian() {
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

Eigen::MatrixXd RestProblem::dense() const {
  Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(num_rows()),
                                                 static_cast<Eigen::Index>(size()));
  for (std::size_t col = 0; col + 1 < column_starts_.size(); ++col) {
    for (auto k = column_starts_[col]; k < column_starts_[col + 1]; ++k)
      matrix(row_indices_[k], static_cast<Eigen::Index>(col)) = values_[k];
  }
  return matrix;
}

std::string RestProblem::row_name(std::size_t row) const {
  if (row >= rows_.size())
    return fmt::format("trim target '{}'", targets_[row - rows_.size()].spec->name);
  const int unknown = rows_[row];
  const std::string owner = system_.variable_owner(unknown);
  return fmt::format("'{}'{}", system_.variable_name(unknown),
                     owner.empty() ? "" : " (component '" + owner + "')");
}

std::vector<double> RestProblem::row_scales() const {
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

void RestProblem::check_trim_structure(bool static_solve) const {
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
        "{}: trim target '{}': nothing the solve may change moves it{}", spec.location.to_string(),
        spec.name,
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

void RestProblem::apply_trim() {
  if (trim_ != nullptr) trim_->apply(system_, theta_);
}

void RestProblem::update_rates() {
  if (cj_ == 0.0) return;
  for (std::size_t i = 0; i < y_.size(); ++i) yp_[i] = cj_ * (y_[i] - previous_[i]);
}

double RestProblem::target_value(const Target& target) {
  if (target.unknown >= 0) return y_[target.unknown];
  return system_.output_value(target.spec->source, t0_, y_.data(), yp_.data());
}

// Rows: the system's solved rows in order, then the targets; within each column the
// system's entries come first, so every column's rows are sorted.
void RestProblem::build_pattern() {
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
void RestProblem::target_entries() {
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
void RestProblem::trim_columns() {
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

void RestProblem::throw_non_finite() const {
  const auto& culprit = system_.first_non_finite();
  throw SimulationError(fmt::format(
      "trim: a non-finite residual with the trim unknowns moved{}",
      culprit ? fmt::format(" (component '{}', {})", culprit->component, culprit->row) : ""));
}

std::vector<TrimmedValue> trimmed_values(const Model& model, const std::vector<double>& theta) {
  std::vector<TrimmedValue> values;
  for (std::size_t k = 0; k < theta.size(); ++k) {
    values.push_back(
        TrimmedValue{model.trim.unknowns[k].name, theta[k], model.trim.unknowns[k].unit});
  }
  return values;
}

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

}  // namespace hpsim::solvers_detail
