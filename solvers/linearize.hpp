// Linearization of a model about a state: the modes of F(t, y, y') = 0.
//
// With E = dF/dy' and J = dF/dy at (t, y, y'), small motions obey E dx/dt + J dx = 0,
// whose modes are the finite generalized eigenvalues of (-J, E); algebraic unknowns only
// add infinite ones, which are dropped. For a complex pair s = -zeta wn +- i wn sqrt(1 -
// zeta^2): natural frequency wn / 2 pi, damping ratio zeta = -Re(s) / |s|.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/numerics/state_space.hpp"

namespace hpsim {

struct Mode {
  std::complex<double> eigenvalue;
  double frequency = 0.0;  // Hz (undamped natural frequency)
  double damping_ratio = 0.0;
  // Every differential unknown's amplitude in this mode (relative to its nominal, scaled
  // to the largest), largest first.
  std::vector<std::pair<std::string, double>> participation;
};

// Modes sorted by natural frequency; for a complex pair only the one with Im > 0.
std::vector<Mode> linear_modes(System& system, double t, const std::vector<double>& y,
                               const std::vector<double>& yp);

// The state-space model of small motions about (t, y, y'), with the algebraic unknowns
// eliminated. Each input is a signal net (named by the output port of the component that
// drives it): its driver's equation is dropped and its value becomes u. With the
// remaining unknowns split into states x (differential) and algebraic z, and rows r,
//   E_x dx/dt + J_x x + J_z z + J_u u = 0   =>   [E_x  J_z] [dx/dt; z] = -J_x x - J_u u,
// which is solvable for [dx/dt; z] exactly when the DAE is index 1 there; its first rows
// give A and B. An output that is a state or an algebraic unknown reads its row; an
// observable h(y, y') is differentiated by central differences and chained through
// dy/d(x, u) and dy'/d(x, u) (dy'/dt of an algebraic unknown taken as 0).
// Throws std::invalid_argument for a singular [E_x  J_z] (index > 1, or a structurally
// singular system) or an input that is not a signal net.
StateSpaceModel linear_state_space(System& system, double t, const std::vector<double>& y,
                                   const std::vector<double>& yp,
                                   const std::vector<int>& input_nets,
                                   const std::vector<Output>& outputs);

// When the solver's iteration matrix dF/dy + cj dF/dy' is singular at (t, y, y'), for
// the step sizes a run uses (cj = 1e3 1/s), the unknowns nothing fixes: a description
// naming them ("the Jacobian has rank 2 of 3; nothing fixes: pressure at o1.a, ..."), or
// std::nullopt when it is regular (or the system too large to check densely).
// The rows of `matrix` that no combination of its columns can satisfy independently of
// the others: the dominant rows of the vectors of its left null space, after row and column
// equilibration (at most `most`); empty when its rows are independent.
std::vector<int> dependent_rows(Eigen::MatrixXd matrix, std::size_t most);

// The signal net that output port `reference` ("drive_command.y") drives: an input of
// linear_state_space(). Throws std::invalid_argument naming what is wrong with it.
int driven_signal_net(const System& system, const std::string& reference);

// The model's outputs called `names`, in that order; all of them when `names` is empty.
// Throws std::invalid_argument for a name that is not an output, listing the outputs.
std::vector<Output> outputs_named(const Model& model, const std::vector<std::string>& names);

std::optional<std::string> singular_unknowns(System& system, double t, const std::vector<double>& y,
                                             const std::vector<double>& yp);

}  // namespace hpsim
