#include "framework/core/registry.hpp"

namespace hpsim {

// Fixed volume of liquid; equations in kDescription (hpsim describe hydraulic.volume).
class Volume final : public ComponentBase<Volume> {
 public:
  static constexpr const char* kDescription =
      "Fixed volume of liquid: the classic lumped compliance with bulk modulus B.\n"
      "  q = (V / B) dp/dt                  q: flow into the volume at port a\n"
      "  mass = rho0 V (1 + (p - p_atm)/B)  stored fluid mass, conserved exactly\n"
      "q is the volume balance dp/dt = B/V q and, as a flow at reference density, the mass\n"
      "balance of a liquid with density linear in p, rho = rho0 (1 + (p - p_atm)/B): its\n"
      "modulus rho dp/drho = B + p - p_atm is B to (p - p_atm)/B (0.7 % at 100 bar). For the\n"
      "constant-modulus liquid use hydraulic.chamber with air_fraction: 0 (either formulation).\n"
      "All ports of a net share its pressure; connect any number of flows to a.";

  explicit Volume(Builder& b)
      : volume_(b.real("volume", "m^3", std::nullopt, Bounds::positive(), "liquid volume")),
        bulk_modulus_(b.fluid_real("bulk_modulus", "bulk_modulus", "Pa", Bounds::positive(),
                                   "bulk modulus of the liquid")),
        density_(b.fluid_real("density", "density", "kg/m^3", Bounds::positive(),
                              "density at atmospheric pressure")),
        port_(b.port("a", Domain::kHydraulic, "fluid connection")),
        mass_(b.observable("mass", "kg", "stored fluid mass")) {
    const double p0 =
        b.real("p0", "Pa", kAtmosphericPressure, Bounds::positive(), "initial pressure (absolute)");
    b.uses_across_derivative(port_);
    b.across_start(port_, p0);
    b.across_nominal(port_, std::max(p0, 1e5));
    const double vapour_pressure =
        b.fluid_real("vapour_pressure", "vapour_pressure", "Pa", Bounds::positive(),
                     "vapour pressure (absolute): the lowest pressure this liquid can hold");
    b.range(port_, Bounds::at_least(vapour_pressure), 0.0,
            "absolute pressure: this constant-modulus liquid does not model cavitation, and "
            "below its vapour pressure it would boil",
            "p >= vapour_pressure");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.add_through(port_, (volume_ / bulk_modulus_) * x.across_derivative(port_));
    x.observe(mass_, density_ * volume_ *
                         (1.0 + (x.across(port_) - kAtmosphericPressure) / bulk_modulus_));
  }

 private:
  double volume_;
  double bulk_modulus_;
  double density_;
  PortId port_;
  ObservableId mass_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Volume, "hydraulic.volume")
