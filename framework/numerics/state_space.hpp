// A linear state-space model, the link between the tools that make one (`hpsim linearize`,
// `hpsim identify`) and the components that use one (control.mpc). Its file format is
// framework/io/state_space_file.hpp.
//
//   continuous:  dx/dt = A x + B u,            y = C x + D u
//   discrete:    x(k+1) = A x(k) + B u(k) + K e(k),  y(k) = C x(k) + D u(k) + e(k)
//
// K is the innovations-form observer gain of an identified model (paper Eqs. 53-54); it
// is zero for a linearization.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace hpsim {

struct StateSpaceModel {
  bool discrete = false;
  double sample_time = 0.0;  // s; discrete models only
  Eigen::MatrixXd A, B, C, D, K;
  std::vector<std::string> states, inputs, outputs;
  // The unit of each input and output (optional: empty, or one per name): C and D give an
  // output per unit of its unit, for an input per unit of its unit.
  std::vector<std::string> input_units, output_units;
  double fit_percent = -1.0;  // < 0: not identified
  std::string source;         // how it was made, written as a comment

  int num_states() const { return static_cast<int>(A.rows()); }
  int num_inputs() const { return static_cast<int>(B.cols()); }
  int num_outputs() const { return static_cast<int>(C.rows()); }
  // Throws std::invalid_argument when the matrix sizes do not agree.
  void check() const;
};

// Zero-order-hold discretization: A_d = exp(A T), B_d = int_0^T exp(A s) ds B.
StateSpaceModel discretize(const StateSpaceModel& continuous, double sample_time);

}  // namespace hpsim
