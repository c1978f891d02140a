#include "components/hydraulic/two_port.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Laminar restrictor; equations in kDescription (hpsim describe hydraulic.laminar_orifice).
class LaminarOrifice final : public ComponentBase<LaminarOrifice> {
 public:
  static constexpr const char* kDescription =
      "Laminar restrictor, flow from a to b proportional to the pressure drop.\n"
      "  q = G dp,  dp = p_a - p_b\n"
      "  q at reference density: laminar mass flow at a given kinematic viscosity nu does\n"
      "  not depend on the density (Hagen-Poiseuille: G = pi d^4 / (128 rho0 nu L) for a\n"
      "  capillary of diameter d and length L).";

  explicit LaminarOrifice(Builder& b)
      : conductance_(b.real("conductance", "m^3/s/Pa", std::nullopt, Bounds::positive(),
                            "flow per pressure drop G, e.g. 1 L/min/bar")),
        a_(b.port("a", Domain::kHydraulic, "inlet (positive flow leaves a)")),
        b_(b.port("b", Domain::kHydraulic, "outlet")),
        flow_(b.observable("flow", "m^3/s", "flow from a to b (at reference density)")),
        pressure_drop_(b.observable("dp", "Pa", "pressure drop p_a - p_b")) {}

  template <class S>
  void residual(Equations<S>& x) const {
    const S dp = pressure_drop(x, a_, b_);
    const S q = conductance_ * dp;
    apply_flow(x, a_, b_, q);
    x.observe(flow_, q);
    x.observe(pressure_drop_, dp);
  }

 private:
  double conductance_;
  PortId a_, b_;
  ObservableId flow_, pressure_drop_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::LaminarOrifice, "hydraulic.laminar_orifice")
