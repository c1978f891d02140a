// Properties of the hydraulic fluid shared by a circuit (the netlist's `fluid:` block).
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace hpsim {

// Defaults: mineral hydraulic oil (ISO VG 32) at 40 degC; the air and vapour values are
// those of the isothermal-liquid model in Simscape Fluids (entrained air 0.5 %, n = 1).
struct Fluid {
  double density = 850.0;              // kg/m^3, at atmospheric pressure
  double bulk_modulus = 1.5e9;         // Pa, liquid without entrained air
  double kinematic_viscosity = 32e-6;  // m^2/s
  double air_fraction = 0.005;         // entrained air volume / liquid volume at 1 atm
  double polytropic_index = 1.0;       // of the entrained air
  double vapour_pressure = 2000.0;     // Pa (absolute): below it pressures stay positive

  // The value of a fluid property by its netlist key, or std::nullopt.
  std::optional<double> get(std::string_view key) const;
  // Sets a property by key; false if the key is unknown.
  bool set(std::string_view key, double value);
  // Netlist keys with their SI units, for the loader and the docs.
  struct Key {
    std::string_view name;
    std::string_view unit;
    std::string_view description;
    double lower;  // admissible range: lower < value (or <= when lower_closed) <= upper
    bool lower_closed;
    double upper;
  };
  static std::span<const Key> keys();
};

}  // namespace hpsim
