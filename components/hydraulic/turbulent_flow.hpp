// The turbulent orifice law with a laminar core, shared by flow restrictions.
#pragma once

#include "framework/core/dual.hpp"

namespace hpsim {

// q = cq_area * sqrt(2/rho) * dp / (dp^2 + dp_t^2)^(1/4)
// Tends to cq_area * sqrt(2|dp|/rho) * sign(dp) for |dp| >> dp_t and is linear in dp
// for |dp| << dp_t, so the flow is smooth through dp = 0 and needs no event there.
// `cq_area` and `density` may be constants or of the residual's scalar type.
template <class S, class Area, class Density>
S regularized_turbulent_flow(const S& dp, const Area& cq_area, const Density& density,
                             double transition_pressure) {
  return cq_area * sqrt(2.0 / density) * dp /
         sqrt(sqrt(dp * dp + transition_pressure * transition_pressure));
}

}  // namespace hpsim

namespace hpsim {

// Orifice flow with the flow-number law (paper Eqs. 2-5), as volume flow at the density
// `density` of the stream:
//   q = Cq A sqrt(2|dp|/rho) sign(dp),  Cq = Cq_max tanh(2 lambda / lambda_crit),
//   lambda = D_h sqrt(2|dp|/rho) / nu.
// Written as q = Cq_max A (2 dp / rho) tanh(k u) / u with u = sqrt(2|dp|/rho) and
// k = 2 D_h / (nu lambda_crit): tanh(k u)/u is even in u, so q is smooth through dp = 0
// (laminar: q ~ dp), and its series is used where sqrt(u^2) has no derivative.
template <class S>
S flow_number_orifice_flow(const S& dp, const S& density, double area, double hydraulic_diameter,
                           double cq_max, double lambda_crit, double viscosity) {
  const double k = 2.0 * hydraulic_diameter / (viscosity * lambda_crit);
  const S u_squared = 2.0 * abs(dp) / density;
  const S ku_squared = k * k * u_squared;
  S tanh_ratio;
  if (ku_squared < 1e-8) {
    tanh_ratio = k * (1.0 - ku_squared / 3.0);
  } else {
    const S u = sqrt(u_squared);
    tanh_ratio = tanh(k * u) / u;
  }
  return cq_max * area * (2.0 * dp / density) * tanh_ratio;
}

}  // namespace hpsim
