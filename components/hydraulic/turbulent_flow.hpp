// The turbulent orifice law with a laminar core, shared by flow restrictions.
#pragma once

#include "framework/dual.hpp"

namespace hpsim {

// q = cq_area * sqrt(2/rho) * dp / (dp^2 + dp_t^2)^(1/4)
// Tends to cq_area * sqrt(2|dp|/rho) * sign(dp) for |dp| >> dp_t and is linear in dp
// for |dp| << dp_t, so the flow is smooth through dp = 0 and needs no event there.
template <class S>
S regularized_turbulent_flow(const S& dp, double cq_area, double density,
                             double transition_pressure) {
  const double scale = cq_area * std::sqrt(2.0 / density);
  return scale * dp / sqrt(sqrt(dp * dp + transition_pressure * transition_pressure));
}

}  // namespace hpsim
