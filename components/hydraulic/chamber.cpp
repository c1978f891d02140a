#include <string>

#include "components/hydraulic/fluid_properties.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Rigid chamber of liquid; equations in kDescription (hpsim describe hydraulic.chamber).
class Chamber final : public ComponentBase<Chamber> {
 public:
  static constexpr const char* kDescription =
      "Rigid chamber of compressible liquid (paper Eq. 8) with pressure-dependent density\n"
      "and bulk modulus from the fluid model (entrained air, vapour pressure).\n"
      "  formulation mass:   sum q_in = (rho(p)/rho0) V / E(p) dp/dt\n"
      "  formulation volume: sum q_in = V / E(p) dp/dt   (dp/dt = E/V q, as classic tools)\n"
      "  q: flows at reference density (mass flow / rho0); mass = rho(p) V, conserved\n"
      "  exactly by the mass formulation only\n"
      "Ports a, b, ... (count: ports) are one node.";

  explicit Chamber(Builder& b) : storage_(b) {
    volume_ = b.real("volume", "m^3", std::nullopt, Bounds::positive(), "chamber volume");
    const double p0 =
        b.real("p0", "Pa", kAtmosphericPressure, Bounds::positive(), "initial pressure (absolute)");
    const long long ports =
        b.integer("ports", 1, Bounds::closed(1, 8), "number of ports (a, b, ...)");
    for (long long i = 0; i < ports; ++i) {
      const PortId port = b.port(std::string(1, static_cast<char>('a' + i)), Domain::kHydraulic,
                                 "fluid connection");
      if (i == 0) {
        port_ = port;
        b.uses_across_derivative(port_);
        b.across_start(port_, p0);
        b.across_nominal(port_, std::max(p0, 1e5));
        declare_pressure_range(b, port_);
      } else {
        b.connect_internally(port_, port);
      }
    }
    pressure_ = b.observable("p", "Pa", "pressure");
    mass_ = b.observable("mass", "kg", "fluid mass");
    bulk_modulus_ = b.observable("bulk_modulus", "Pa", "effective bulk modulus E(p)");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& p = x.across(port_);
    x.add_through(port_, storage_.flow(p, x.across_derivative(port_), S(volume_), S(0.0)));
    x.observe(pressure_, p);
    x.observe(mass_, storage_.mass(p, S(volume_)));
    x.observe(bulk_modulus_, storage_.fluid().effective_bulk_modulus(p));
  }

 private:
  FluidStorage storage_;
  double volume_ = 0.0;
  PortId port_;
  ObservableId pressure_, mass_, bulk_modulus_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Chamber, "hydraulic.chamber")
