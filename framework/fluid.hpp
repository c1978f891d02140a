// Properties of the hydraulic fluid shared by a circuit (the netlist's `fluid:` block).
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace hpsim {

struct Fluid {
  double density = 850.0;               // kg/m^3, mineral oil at 40 degC
  double bulk_modulus = 1.5e9;          // Pa, liquid without entrained air
  double kinematic_viscosity = 32e-6;   // m^2/s, ISO VG 32 at 40 degC

  // The value of a fluid property by its netlist key, or std::nullopt.
  std::optional<double> get(std::string_view key) const;
  // Sets a property by key; false if the key is unknown.
  bool set(std::string_view key, double value);
  // Netlist keys with their SI units, for the loader and the docs.
  struct Key {
    std::string_view name;
    std::string_view unit;
    std::string_view description;
  };
  static std::span<const Key> keys();
};

}  // namespace hpsim
