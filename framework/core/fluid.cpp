#include "framework/core/fluid.hpp"

#include <array>

namespace hpsim {

namespace {
constexpr double kHuge = 1e300;
constexpr std::array<Fluid::Key, 6> kFluidKeys{{
    {"density", "kg/m^3", "density at atmospheric pressure (with its entrained air)", 0.0, false,
     kHuge},
    {"bulk_modulus", "Pa", "bulk modulus of the liquid", 0.0, false, kHuge},
    {"viscosity", "m^2/s", "kinematic viscosity", 0.0, false, kHuge},
    {"air_fraction", "1", "entrained air volume per liquid volume at atmospheric pressure", 0.0,
     true, 1.0},
    {"polytropic_index", "1", "polytropic index of the entrained air", 1.0, true, 1.67},
    {"vapour_pressure", "Pa", "vapour pressure (absolute)", 0.0, false, kHuge},
}};
}  // namespace

std::span<const Fluid::Key> Fluid::keys() { return kFluidKeys; }

std::optional<double> Fluid::get(std::string_view key) const {
  if (key == "density") return density;
  if (key == "bulk_modulus") return bulk_modulus;
  if (key == "viscosity") return kinematic_viscosity;
  if (key == "air_fraction") return air_fraction;
  if (key == "polytropic_index") return polytropic_index;
  if (key == "vapour_pressure") return vapour_pressure;
  return std::nullopt;
}

bool Fluid::set(std::string_view key, double value) {
  if (key == "density") {
    density = value;
  } else if (key == "bulk_modulus") {
    bulk_modulus = value;
  } else if (key == "viscosity") {
    kinematic_viscosity = value;
  } else if (key == "air_fraction") {
    air_fraction = value;
  } else if (key == "polytropic_index") {
    polytropic_index = value;
  } else if (key == "vapour_pressure") {
    vapour_pressure = value;
  } else {
    return false;
  }
  return true;
}

}  // namespace hpsim
