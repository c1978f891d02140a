// Linearization of a model about a state: the modes of F(t, y, y') = 0.
//
// With E = dF/dy' and J = dF/dy at (t, y, y'), small motions obey E dx/dt + J dx = 0,
// whose modes are the finite generalized eigenvalues of (-J, E); algebraic unknowns only
// add infinite ones, which are dropped. For a complex pair s = -zeta wn +- i wn sqrt(1 -
// zeta^2): natural frequency wn / 2 pi, damping ratio zeta = -Re(s) / |s|.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "framework/system.hpp"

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

}  // namespace hpsim
