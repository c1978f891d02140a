// Physical domains of acausal ports, and the directed signal domain.
//
// Each acausal port carries one across variable (shared by every port of a net) and
// one through variable (what flows from the net into the component at that port).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace hpsim {

enum class Domain { kHydraulic, kTranslational, kRotational, kSignal };

struct DomainInfo {
  std::string_view name;          // as written in docs and errors
  std::string_view across_name;   // "pressure"
  std::string_view across_unit;   // SI unit symbol
  std::string_view through_name;  // "flow"
  std::string_view through_unit;
  double across_nominal;  // typical magnitude: scales absolute tolerances
  double through_nominal;
  double across_start;  // start value of a net no component gives one for
};

const DomainInfo& domain_info(Domain domain);
std::optional<Domain> domain_from_name(std::string_view name);

// Atmospheric pressure: the default tank pressure and the start pressure of a
// hydraulic net. hpsim's pressures are absolute.
inline constexpr double kAtmosphericPressure = 101325.0;
inline constexpr double kStandardGravity = 9.80665;

}  // namespace hpsim
