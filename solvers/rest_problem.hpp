// The equations of a model at rest, as the static-equilibrium solve and the trimmed settle
// (solvers/static_equilibrium.hpp) give them to KINSOL, and what both report from them.
// Internal to the library, between solvers/static_equilibrium.cpp, solvers/trimmed_rest.cpp
// and solvers/rest_solver.cpp.
#pragma once

#include <fmt/format.h>
#include <sundials/sundials_types.h>

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/assembly/trim.hpp"
#include "solvers/simulator.hpp"
#include "solvers/static_equilibrium.hpp"

namespace hpsim::solvers_detail {

// A trim target as the solve reads it.
struct Target {
  const TrimTarget* spec = nullptr;
  int unknown = -1;           // the state or net it reads; -1 for an observable
  std::vector<int> unknowns;  // an observable's: its component's unknowns
};

// The equations `rows` for the unknowns `free_vars` (the rest held at `y`), with the trim's
// unknowns and targets added and its held signals at their values: at rest (y' = 0) for the
// static solve, or one implicit Euler step y' = (y - y_previous) / h of the trimmed settle.
class RestProblem {
 public:
  RestProblem(System& system, double t0, std::vector<int> free_vars, std::vector<int> rows,
              TrimParameters* trim);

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
  void pack(double* u) const;
  void unpack(const double* u);

  // The equations at the unknowns last unpacked; false if a component gave a non-finite value.
  bool evaluate(double* out);

  // The Jacobian at the unknowns last unpacked, in compressed sparse columns.
  void jacobian();

  const std::vector<sunindextype>& column_starts() const { return column_starts_; }
  const std::vector<sunindextype>& row_indices() const { return row_indices_; }
  const std::vector<double>& values() const { return values_; }
  int pattern_version() const { return pattern_version_; }

  Eigen::MatrixXd dense() const;

  // What row `row` of the solved equations is, for messages.
  std::string row_name(std::size_t row) const;

  // Each equation's sensitivity to a nominal change of the unknowns: how far from zero a
  // balanced equation may be (see the KINSOL tolerance in solvers/rest_solver.cpp).
  std::vector<double> row_scales() const;

  // Refuses targets nothing solved can move and unknowns that move nothing solved.
  void check_trim_structure(bool static_solve) const;

 private:
  void apply_trim();
  void update_rates();
  double target_value(const Target& target);
  void build_pattern();
  void target_entries();
  void trim_columns();
  [[noreturn]] void throw_non_finite() const;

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

std::vector<TrimmedValue> trimmed_values(const Model& model, const std::vector<double>& theta);

// "\n  trim unknowns: a = 0.1 m, ...; targets: body.pitch = 0.01 rad (wanted 0 rad), ..."
std::string trim_state(RestProblem& problem);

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

}  // namespace hpsim::solvers_detail
