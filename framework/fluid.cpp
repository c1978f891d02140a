#include "framework/fluid.hpp"

#include <array>

namespace hpsim {

namespace {
constexpr std::array<Fluid::Key, 6> kFluidKeys{{
    {"density", "kg/m^3", "density at atmospheric pressure (with its entrained air)"},
    {"bulk_modulus", "Pa", "bulk modulus of the liquid"},
    {"viscosity", "m^2/s", "kinematic viscosity"},
    {"air_fraction", "1", "entrained air volume per liquid volume at atmospheric pressure"},
    {"polytropic_index", "1", "polytropic index of the entrained air"},
    {"vapour_pressure", "Pa", "vapour pressure (absolute)"},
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
