// A restriction between hydraulic ports a and b, shared by orifices and valves: the pressure
// drop that drives it and the flow it passes from net to net (as apply_tension for forces).
#pragma once

#include <type_traits>

#include "framework/core/component.hpp"

namespace hpsim {

// dp = p_a - p_b: positive when it drives flow from a to b.
template <class S>
S pressure_drop(const Equations<S>& x, PortId a, PortId b) {
  return x.across(a) - x.across(b);
}

// Passes the flow q from a to b (at reference density): the net at a loses q to the
// restriction, the net at b receives it. Only `x` fixes S, so a flow that converts to S (a
// constant) is accepted too.
template <class S>
void apply_flow(Equations<S>& x, PortId a, PortId b, const std::type_identity_t<S>& flow) {
  x.add_through(a, flow);
  x.add_through(b, -flow);
}

}  // namespace hpsim
