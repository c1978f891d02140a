#include "framework/core/domain.hpp"

#include <array>

namespace hpsim {

namespace {
constexpr std::array<DomainInfo, 4> kDomains{{
    {"hydraulic", "pressure", "Pa", "flow", "m^3/s", 1e5, 1e-4, kAtmosphericPressure},
    {"translational", "velocity", "m/s", "force", "N", 1.0, 1e3, 0.0},
    {"rotational", "angular velocity", "rad/s", "torque", "N*m", 1.0, 1e2, 0.0},
    {"signal", "value", "1", "", "", 1.0, 1.0, 0.0},
}};
}  // namespace

const DomainInfo& domain_info(Domain domain) { return kDomains[static_cast<int>(domain)]; }

std::optional<Domain> domain_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kDomains.size(); ++i) {
    if (kDomains[i].name == name) return static_cast<Domain>(i);
  }
  return std::nullopt;
}

}  // namespace hpsim
