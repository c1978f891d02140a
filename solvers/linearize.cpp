#include "solvers/linearize.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace hpsim {

namespace {
Eigen::MatrixXd dense_jacobian(System& system, double t, const std::vector<double>& y,
                               const std::vector<double>& yp, double cj) {
  std::vector<double> values;
  system.jacobian(t, y.data(), yp.data(), cj, values);
  const int n = system.size();
  Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(n, n);
  for (int col = 0; col < n; ++col) {
    for (auto k = system.column_starts()[col]; k < system.column_starts()[col + 1]; ++k) {
      matrix(system.row_indices()[k], col) = values[k];
    }
  }
  return matrix;
}

// Row and column scalings that bring the largest entry of every row, then of every
// column, of [first second] to 1: they leave eigenvalues and ranks as they are but let a
// pressure node's compliance (1e-13 m^3/Pa) beside a mass (1e4 kg) read as nonzero.
// Scales both matrices in place; `second` may be empty.
struct Equilibration {
  Eigen::VectorXd rows, columns;
};
Equilibration equilibrate(Eigen::MatrixXd& first, Eigen::MatrixXd& second) {
  const bool pencil = second.size() > 0;
  auto largest = [](const auto& a, const auto& b, bool both) {
    const double value = a.cwiseAbs().maxCoeff();
    return both ? std::max(value, b.cwiseAbs().maxCoeff()) : value;
  };
  Equilibration scale{Eigen::VectorXd::Ones(first.rows()), Eigen::VectorXd::Ones(first.cols())};
  for (Eigen::Index i = 0; i < first.rows(); ++i) {
    const double size = largest(first.row(i), pencil ? second.row(i) : first.row(i), pencil);
    if (size > 0.0) scale.rows(i) = 1.0 / size;
  }
  first = scale.rows.asDiagonal() * first;
  if (pencil) second = scale.rows.asDiagonal() * second;
  for (Eigen::Index j = 0; j < first.cols(); ++j) {
    const double size = largest(first.col(j), pencil ? second.col(j) : first.col(j), pencil);
    if (size > 0.0) scale.columns(j) = 1.0 / size;
  }
  first = first * scale.columns.asDiagonal();
  if (pencil) second = second * scale.columns.asDiagonal();
  return scale;
}

// The indices of the largest entries of `vector` (at most `most`, and only those within
// 1e-6 of the largest), largest first: the unknowns a null vector moves.
std::vector<int> dominant_entries(const Eigen::VectorXd& vector, std::size_t most) {
  std::vector<int> order(static_cast<std::size_t>(vector.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::fabs(vector(a)) > std::fabs(vector(b)); });
  std::vector<int> kept;
  for (int k : order) {
    if (kept.size() == most || std::fabs(vector(k)) < 1e-6 * std::fabs(vector(order[0]))) break;
    kept.push_back(k);
  }
  return kept;
}
}  // namespace

std::vector<Mode> linear_modes(System& system, double t, const std::vector<double>& y,
                               const std::vector<double>& yp) {
  Eigen::MatrixXd stiffness = dense_jacobian(system, t, y, yp, 0.0);
  Eigen::MatrixXd inertia = dense_jacobian(system, t, y, yp, 1.0) - stiffness;
  const Equilibration scale = equilibrate(stiffness, inertia);
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> solver(-stiffness, inertia, true);
  std::vector<Mode> modes;
  const auto& alphas = solver.alphas();
  const auto& betas = solver.betas();
  const auto& vectors = solver.eigenvectors();
  for (Eigen::Index i = 0; i < alphas.size(); ++i) {
    if (std::fabs(betas(i)) < 1e-12 * std::max(1.0, std::abs(alphas(i)))) continue;  // infinite
    const std::complex<double> s = alphas(i) / betas(i);
    if (s.imag() < 0.0) continue;  // report each complex pair once
    Mode mode;
    mode.eigenvalue = s;
    const double magnitude = std::abs(s);
    mode.frequency = magnitude / (2.0 * std::numbers::pi);
    mode.damping_ratio = magnitude > 0.0 ? -s.real() / magnitude : 1.0;
    std::vector<std::pair<double, int>> weights;
    double largest = 0.0;
    for (int k = 0; k < system.size(); ++k) {
      if (system.differential()[k] < 0.5) continue;  // states only: forces follow them
      const double weight = std::abs(vectors(k, i)) * scale.columns(k) / system.nominal()[k];
      weights.emplace_back(weight, k);
      largest = std::max(largest, weight);
    }
    std::sort(weights.begin(), weights.end(), std::greater<>());
    for (const auto& [weight, k] : weights) {
      mode.participation.emplace_back(system.variable_name(k),
                                      largest > 0 ? weight / largest : 0.0);
    }
    modes.push_back(std::move(mode));
  }
  std::sort(modes.begin(), modes.end(),
            [](const Mode& a, const Mode& b) { return a.frequency < b.frequency; });
  return modes;
}

StateSpaceModel linear_state_space(System& system, double t, const std::vector<double>& y,
                                   const std::vector<double>& yp,
                                   const std::vector<int>& input_nets,
                                   const std::vector<Output>& outputs) {
  const int n = system.size();
  std::vector<int> input_of(n, -1);
  for (std::size_t i = 0; i < input_nets.size(); ++i) {
    const int net = input_nets[i];
    if (net < 0 || net >= system.num_nets() || system.net_domain(net) != Domain::kSignal)
      throw std::invalid_argument("an input must be a signal net");
    input_of[net] = static_cast<int>(i);
  }
  const Eigen::MatrixXd stiffness = dense_jacobian(system, t, y, yp, 0.0);
  const Eigen::MatrixXd inertia = dense_jacobian(system, t, y, yp, 1.0) - stiffness;
  for (int k = 0; k < n; ++k) {
    if (system.differential()[k] < 0.5 && inertia.col(k).cwiseAbs().maxCoeff() > 0.0) {
      throw std::invalid_argument(fmt::format(
          "the DAE is not index 1 at this point: the equations use the rate of '{}', which is "
          "algebraic (its value is imposed or follows from other unknowns)",
          system.variable_name(k)));
    }
  }
  // A differential unknown whose rate no equation uses at this point (a node whose only
  // storage, an accumulator, is empty) is algebraic here. One that no equation fixes at
  // all (that node with its valves shut too) leaves a zero row and a zero column: it is
  // held at its operating value, and the pair is dropped.
  auto column_is_zero = [&](int k) {
    return inertia.col(k).cwiseAbs().maxCoeff() == 0.0 &&
           stiffness.col(k).cwiseAbs().maxCoeff() == 0.0;
  };
  std::vector<int> states, algebraic, rows;
  std::vector<bool> held(n, false);
  for (int k = 0; k < n; ++k) {
    if (input_of[k] >= 0) continue;
    const bool stores = inertia.col(k).cwiseAbs().maxCoeff() > 0.0;
    if (!stores && column_is_zero(k)) {
      held[k] = true;
      continue;
    }
    (stores ? states : algebraic).push_back(k);
  }
  // A signal net's row is its driver's equation: an input's is dropped.
  for (int k = 0; k < n; ++k) {
    if (input_of[k] >= 0) continue;
    const bool empty = inertia.row(k).cwiseAbs().maxCoeff() == 0.0 &&
                       stiffness.row(k).cwiseAbs().maxCoeff() == 0.0;
    if (!empty) rows.push_back(k);
  }
  const auto r = static_cast<Eigen::Index>(states.size() + algebraic.size());
  if (static_cast<Eigen::Index>(rows.size()) != r) {
    throw std::invalid_argument(fmt::format(
        "the DAE is not index 1 at this point: {} equations for {} unknowns once the unknowns "
        "no equation uses are set aside (a structurally singular system)",
        rows.size(), r));
  }
  const auto nx = static_cast<Eigen::Index>(states.size());
  const auto nu = static_cast<Eigen::Index>(input_nets.size());
  Eigen::MatrixXd lhs(r, r), rhs(r, nx + nu);
  for (Eigen::Index i = 0; i < r; ++i) {
    for (Eigen::Index j = 0; j < nx; ++j) {
      lhs(i, j) = inertia(rows[i], states[j]);
      rhs(i, j) = -stiffness(rows[i], states[j]);
    }
    for (Eigen::Index j = nx; j < r; ++j) lhs(i, j) = stiffness(rows[i], algebraic[j - nx]);
    for (Eigen::Index j = 0; j < nu; ++j) rhs(i, nx + j) = -stiffness(rows[i], input_nets[j]);
  }
  Eigen::MatrixXd none;
  const Equilibration scale = equilibrate(lhs, none);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(lhs);
  if (lu.rank() < r) {
    std::vector<std::string> names;
    for (int j : dominant_entries(lu.kernel().col(0), 4)) {
      names.push_back(j < nx ? "rate of " + system.variable_name(states[j])
                             : system.variable_name(algebraic[j - nx]));
    }
    throw std::invalid_argument(fmt::format(
        "the DAE is not index 1 at this point: [dF/dx', dF/dz] has rank {} of {}, so the "
        "algebraic unknowns are not fixed by the states and inputs (a constraint between "
        "states, or a structurally singular system); undetermined: {}",
        lu.rank(), r, fmt::join(names, "; ")));
  }
  // Each unknown y_k and rate y'_k as a linear function of [x; u].
  const Eigen::MatrixXd solution =
      scale.columns.asDiagonal() * lu.solve(scale.rows.asDiagonal() * rhs);
  Eigen::MatrixXd value_map = Eigen::MatrixXd::Zero(n, nx + nu);
  Eigen::MatrixXd rate_map = Eigen::MatrixXd::Zero(n, nx + nu);
  for (Eigen::Index j = 0; j < nx; ++j) {
    value_map(states[j], j) = 1.0;
    rate_map.row(states[j]) = solution.row(j);
  }
  for (Eigen::Index j = nx; j < r; ++j) value_map.row(algebraic[j - nx]) = solution.row(j);
  for (Eigen::Index j = 0; j < nu; ++j) value_map(input_nets[j], nx + j) = 1.0;

  StateSpaceModel model;
  model.A = solution.topLeftCorner(nx, nx);
  model.B = solution.topRightCorner(nx, nu);
  model.C.resize(static_cast<Eigen::Index>(outputs.size()), nx);
  model.D.resize(static_cast<Eigen::Index>(outputs.size()), nu);
  for (int k : states) model.states.push_back(system.variable_name(k));
  for (int net : input_nets) {
    model.inputs.push_back(system.variable_name(net));
    model.input_units.push_back(system.variable_unit(net));
  }
  std::vector<double> y_probe = y, yp_probe = yp;
  // d item / d [x; u]: a state's or an algebraic unknown's row; an observable's by central
  // differences; an expression's by the chain rule over its items.
  std::function<Eigen::RowVectorXd(const Output&)> item_gain = [&](const Output& item) {
    if (const int unknown = system.output_unknown(item); unknown >= 0) {
      return Eigen::RowVectorXd(value_map.row(unknown));
    }
    Eigen::RowVectorXd gain = Eigen::RowVectorXd::Zero(nx + nu);
    if (item.source == OutputSource::kExpression) {
      std::vector<double> values;
      for (const Output& operand : item.operands)
        values.push_back(system.output_value(operand, t, y.data(), yp.data()));
      const std::vector<double> slopes = item.expression->gradient(values);
      for (std::size_t k = 0; k < slopes.size(); ++k) {
        if (slopes[k] != 0.0) gain += slopes[k] * item_gain(item.operands[k]);
      }
      return gain;
    }
    for (int k = 0; k < n; ++k) {
      const double step = 1e-6 * std::max(std::fabs(y[k]), system.nominal()[k]);
      for (auto* probe : {&y_probe, &yp_probe}) {
        const double saved = (*probe)[k];
        (*probe)[k] = saved + step;
        const double above = system.output_value(item, t, y_probe.data(), yp_probe.data());
        (*probe)[k] = saved - step;
        const double below = system.output_value(item, t, y_probe.data(), yp_probe.data());
        (*probe)[k] = saved;
        const double slope = (above - below) / (2.0 * step);
        if (slope != 0.0) gain += slope * (probe == &y_probe ? value_map : rate_map).row(k);
      }
    }
    return gain;
  };
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    model.outputs.push_back(outputs[o].name);
    model.output_units.push_back(outputs[o].unit);
    // Rows in the unit the output is recorded in: per unit of `unit`, not per SI unit.
    const Eigen::RowVectorXd gain = item_gain(outputs[o]) / outputs[o].scale;
    // A block of an empty matrix is undefined in Eigen: no states or no inputs, no row.
    if (nx > 0) model.C.row(static_cast<Eigen::Index>(o)) = gain.head(nx);
    if (nu > 0) model.D.row(static_cast<Eigen::Index>(o)) = gain.tail(nu);
  }
  return model;
}

std::vector<int> dependent_rows(Eigen::MatrixXd matrix, std::size_t most) {
  Eigen::MatrixXd none;
  equilibrate(matrix, none);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(matrix.transpose());
  std::vector<int> rows;
  if (lu.rank() == matrix.rows()) return rows;
  const Eigen::MatrixXd kernel = lu.kernel();
  for (Eigen::Index k = 0; k < kernel.cols() && rows.size() < most; ++k) {
    for (int row : dominant_entries(kernel.col(k), most)) {
      if (rows.size() < most && std::find(rows.begin(), rows.end(), row) == rows.end())
        rows.push_back(row);
    }
  }
  return rows;
}

std::optional<std::string> singular_unknowns(System& system, double t, const std::vector<double>& y,
                                             const std::vector<double>& yp) {
  const int n = system.size();
  if (n == 0 || n > 3000) return std::nullopt;
  Eigen::MatrixXd matrix = dense_jacobian(system, t, y, yp, 1e3);
  if (!matrix.allFinite()) return std::nullopt;
  Eigen::MatrixXd none;
  equilibrate(matrix, none);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(matrix);
  if (lu.rank() == n) return std::nullopt;
  std::vector<std::string> names;
  for (int k : dominant_entries(lu.kernel().col(0), 5)) {
    const std::string owner = system.variable_owner(k);
    names.push_back(system.variable_name(k) +
                    (owner.empty() ? "" : " (component '" + owner + "')"));
  }
  return fmt::format("the Jacobian is singular (rank {} of {}); nothing fixes: {}", lu.rank(), n,
                     fmt::join(names, "; "));
}

int driven_signal_net(const System& system, const std::string& reference) {
  const Model& model = system.model();
  const std::size_t dot = reference.rfind('.');
  const int component =
      dot == std::string::npos ? -1 : model.find_component(reference.substr(0, dot));
  if (component < 0) {
    throw std::invalid_argument(
        fmt::format("'{}' is not 'component.port' of a component of {}", reference, model.name));
  }
  const Declaration& declaration = model.components[component].component->declaration();
  const int port = declaration.find_port(reference.substr(dot + 1));
  if (port < 0 || declaration.ports[port].direction != PortDirection::kOutput) {
    throw std::invalid_argument(fmt::format("'{}': component '{}' ({}) has no signal output '{}'",
                                            reference, model.components[component].name,
                                            model.components[component].type->name,
                                            reference.substr(dot + 1)));
  }
  const Output net{reference, "1", component, OutputSource::kAcross, port, {}};
  return system.output_unknown(net);
}

std::vector<Output> outputs_named(const Model& model, const std::vector<std::string>& names) {
  if (names.empty()) return model.outputs;
  std::vector<Output> outputs;
  for (const std::string& name : names) {
    const auto found = std::find_if(model.outputs.begin(), model.outputs.end(),
                                    [&](const Output& output) { return output.name == name; });
    if (found == model.outputs.end()) {
      std::vector<std::string> available;
      for (const Output& output : model.outputs) available.push_back(output.name);
      throw std::invalid_argument(fmt::format("'{}' is not an output of {} (outputs: {})", name,
                                              model.name, fmt::join(available, ", ")));
    }
    outputs.push_back(*found);
  }
  return outputs;
}

}  // namespace hpsim
