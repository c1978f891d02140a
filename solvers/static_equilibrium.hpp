// Static equilibrium: the start state in which a model is at rest under its loads.
//
// Solves F(t0, y, 0) = 0 with KINSOL for the deflections declared free at rest (springs,
// tyres) and the algebraic unknowns, holding everything else at its start value:
// velocities, positions, pressures, gas states and modes. The equations solved are the
// force (torque) balances of the mechanical nets and the algebraic equations; a
// hydraulic circuit's balances are left out, because its fluid inventory is a conserved
// quantity the equations at rest do not fix.
#pragma once

#include <vector>

#include "framework/system.hpp"

namespace hpsim {

struct EquilibriumReport {
  int unknowns = 0;
  long iterations = 0;
  double residual_norm = 0.0;  // scaled, at the solution
};

// Replaces the free entries of `y` (the system's start values on entry) by their
// equilibrium values. Throws SimulationError with a diagnosis if there is none.
EquilibriumReport solve_static_equilibrium(System& system, double t0, std::vector<double>& y);

}  // namespace hpsim
