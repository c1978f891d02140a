#include "framework/numerics/state_space.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace hpsim {

void StateSpaceModel::check() const {
  const auto n = A.rows();
  auto require = [](bool condition, const std::string& message) {
    if (!condition) throw std::invalid_argument(message);
  };
  require(A.cols() == n, fmt::format("A must be square (is {} x {})", A.rows(), A.cols()));
  require(B.rows() == n, fmt::format("B must have {} rows, one per state (has {})", n, B.rows()));
  require(C.cols() == n,
          fmt::format("C must have {} columns, one per state (has {})", n, C.cols()));
  require(D.rows() == C.rows() && D.cols() == B.cols(),
          fmt::format("D must be {} x {} (outputs x inputs), is {} x {}", C.rows(), B.cols(),
                      D.rows(), D.cols()));
  require(K.size() == 0 || (K.rows() == n && K.cols() == C.rows()),
          fmt::format("K must be {} x {} (states x outputs), is {} x {}", n, C.rows(), K.rows(),
                      K.cols()));
  require(!discrete || sample_time > 0.0, "a discrete model needs sample_time > 0");
  for (const Eigen::MatrixXd* m : {&A, &B, &C, &D, &K})
    require(m->allFinite(), "the matrices must be finite");
}

StateSpaceModel discretize(const StateSpaceModel& continuous, double sample_time) {
  const auto n = continuous.num_states();
  const auto m = continuous.num_inputs();
  // exp([[A, B], [0, 0]] T) = [[A_d, B_d], [0, I]]
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = continuous.A * sample_time;
  augmented.topRightCorner(n, m) = continuous.B * sample_time;
  const Eigen::MatrixXd exponential = augmented.exp();
  StateSpaceModel discrete = continuous;
  discrete.discrete = true;
  discrete.sample_time = sample_time;
  discrete.A = exponential.topLeftCorner(n, n);
  discrete.B = exponential.topRightCorner(n, m);
  discrete.K = Eigen::MatrixXd::Zero(n, continuous.num_outputs());
  discrete.source += fmt::format(", zero-order hold at {:g} s", sample_time);
  return discrete;
}

}  // namespace hpsim
