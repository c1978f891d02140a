#include "framework/fluid.hpp"

#include <array>

namespace hpsim {

namespace {
constexpr std::array<Fluid::Key, 3> kFluidKeys{{
    {"density", "kg/m^3", "density at atmospheric pressure"},
    {"bulk_modulus", "Pa", "bulk modulus of the liquid"},
    {"viscosity", "m^2/s", "kinematic viscosity"},
}};
}  // namespace

std::span<const Fluid::Key> Fluid::keys() { return kFluidKeys; }

std::optional<double> Fluid::get(std::string_view key) const {
  if (key == "density") return density;
  if (key == "bulk_modulus") return bulk_modulus;
  if (key == "viscosity") return kinematic_viscosity;
  return std::nullopt;
}

bool Fluid::set(std::string_view key, double value) {
  if (key == "density") {
    density = value;
  } else if (key == "bulk_modulus") {
    bulk_modulus = value;
  } else if (key == "viscosity") {
    kinematic_viscosity = value;
  } else {
    return false;
  }
  return true;
}

}  // namespace hpsim
