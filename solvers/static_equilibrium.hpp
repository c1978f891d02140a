// Static equilibrium: the start state in which a model is at rest under its loads, and the
// trim (Model::trim) that solves parameters so that named states sit at given values there.
//
// solve_static_equilibrium (`start: equilibrium`) solves F(t0, y, 0) = 0 with KINSOL for the
// deflections declared free at rest (springs, tyres) and the algebraic unknowns, holding
// everything else at its start value: velocities, positions, pressures, gas states and
// modes. The equations solved are the force (torque) balances of the mechanical nets and
// the algebraic equations; a hydraulic circuit's balances are left out, because its fluid
// inventory is a conserved quantity the equations at rest do not fix.
//
// solve_trimmed_rest (`start: settle` with a trim) lets the model come to rest from its
// start state instead, as the settle does, but by implicit Euler steps of growing
// pseudo-time h, each a KINSOL solve of F(t0, y, (y - y_previous) / h) = 0 over all
// unknowns with the settle's damping on: positions and strokes move with the deflections
// and hydraulic circuits keep their fluid. It stops when a step of h = settle_time no
// longer changes the velocities, the algebraic unknowns or the trim's values.
//
// With a trim, its unknowns join the solved ones and its targets the equations (target
// value - wanted value = 0); a signal it holds has its driver's equation replaced by
// signal - held value = 0 (the roads under a vehicle trimmed on level ground). A trim unknown acts
// on component parameters linearly (the loader checked it); its Jacobian column is a forward
// difference of the residual over a step of 1e-7 of its magnitude, the components it reaches being
// rebuilt with the moved parameters. A target's row is exact for a state; for an observable it is a
// central difference over the unknowns of its component.
#pragma once

#include <vector>

#include "framework/assembly/system.hpp"

namespace hpsim {

struct EquilibriumReport {
  int unknowns = 0;
  long iterations = 0;         // Newton iterations, over all steps
  double residual_norm = 0.0;  // scaled, at the solution
  int steps = 0;               // pseudo-time steps of solve_trimmed_rest; 0 for the static solve
  std::vector<TrimmedValue> trimmed;  // the trim's solved values (also in system.trimmed())
};

// Replaces the free entries of `y` (the system's start values on entry) by their
// equilibrium values, and solves the model's trim with them. Throws SimulationError with a
// diagnosis if there is none.
EquilibriumReport solve_static_equilibrium(System& system, double t0, std::vector<double>& y);

// Replaces `y` (the start state on entry) by the rest state the model comes to from it,
// with the trim's unknowns solved so that its targets hold there; the system keeps its
// components rebuilt with the solved values. Throws SimulationError if no rest is found.
EquilibriumReport solve_trimmed_rest(System& system, double t0, double settle_time,
                                     double settle_damping, std::vector<double>& y);

}  // namespace hpsim
