// Stamping of an internal force between two flanges, shared by springs and dampers.
#pragma once

#include "framework/core/component.hpp"

namespace hpsim {

// A tension T (positive when the element pulls its flanges together): the net at b
// holds the element with +T, the net at a with -T.
template <class S>
void apply_tension(Equations<S>& x, PortId a, PortId b, const S& tension) {
  x.add_through(a, -tension);
  x.add_through(b, tension);
}

}  // namespace hpsim
