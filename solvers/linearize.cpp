#include "solvers/linearize.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace hpsim {

namespace {
Eigen::MatrixXd dense_jacobian(System& system, double t, const std::vector<double>& y,
                               const std::vector<double>& yp, double cj) {
  std::vector<double> values(system.nonzeros());
  system.jacobian(t, y.data(), yp.data(), cj, values.data());
  const int n = system.size();
  Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(n, n);
  for (int col = 0; col < n; ++col) {
    for (auto k = system.column_starts()[col]; k < system.column_starts()[col + 1]; ++k) {
      matrix(system.row_indices()[k], col) = values[k];
    }
  }
  return matrix;
}
}  // namespace

std::vector<Mode> linear_modes(System& system, double t, const std::vector<double>& y,
                               const std::vector<double>& yp) {
  const Eigen::MatrixXd stiffness = dense_jacobian(system, t, y, yp, 0.0);
  const Eigen::MatrixXd inertia = dense_jacobian(system, t, y, yp, 1.0) - stiffness;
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
      const double weight = std::abs(vectors(k, i)) / system.nominal()[k];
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

}  // namespace hpsim
