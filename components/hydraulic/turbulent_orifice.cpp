#include <numbers>

#include "components/hydraulic/turbulent_flow.hpp"
#include "components/hydraulic/two_port.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Sharp-edged orifice; equations in kDescription (hpsim describe hydraulic.turbulent_orifice).
// Its density is constant so that with hydraulic.volume it makes circuits of constant fluid
// properties: closed forms, and the framework benchmark bench/volume_chain.
class TurbulentOrifice final : public ComponentBase<TurbulentOrifice> {
 public:
  static constexpr const char* kDescription =
      "Orifice with constant discharge coefficient, flow from a to b.\n"
      "  q = Cq A sqrt(2/rho) dp / (dp^2 + dp_t^2)^(1/4),  dp = p_a - p_b,  A = pi d^2/4\n"
      "Turbulent (q ~ sqrt|dp|) for |dp| >> dp_t, linear for |dp| << dp_t: smooth at dp = 0.\n"
      "rho is constant (the parameter density), not rho(p): the textbook orifice, like\n"
      "hydraulic.volume; q is then also the flow at reference density. hydraulic.orifice\n"
      "takes rho at the mean pressure from the fluid model.";

  explicit TurbulentOrifice(Builder& b) {
    const double diameter =
        b.real("diameter", "m", std::nullopt, Bounds::positive(), "orifice diameter");
    const double cq =
        b.real("cq", "1", 0.7, Bounds::open_closed(0.0, 1.0), "discharge coefficient");
    cq_area_ = cq * std::numbers::pi / 4.0 * diameter * diameter;
    density_ = b.fluid_real("density", "density", "kg/m^3", Bounds::positive(), "fluid density");
    transition_pressure_ = b.real("transition_pressure", "Pa", 1e3, Bounds::positive(),
                                  "pressure drop of the laminar-turbulent transition");
    a_ = b.port("a", Domain::kHydraulic, "inlet (positive flow leaves a)");
    b_ = b.port("b", Domain::kHydraulic, "outlet");
    flow_ = b.observable("flow", "m^3/s", "flow from a to b");
    pressure_drop_ = b.observable("dp", "Pa", "pressure drop p_a - p_b");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S dp = pressure_drop(x, a_, b_);
    const S q = regularized_turbulent_flow(dp, cq_area_, density_, transition_pressure_);
    apply_flow(x, a_, b_, q);
    x.observe(flow_, q);
    x.observe(pressure_drop_, dp);
  }

 private:
  double cq_area_ = 0.0;
  double density_ = 0.0;
  double transition_pressure_ = 0.0;
  PortId a_, b_;
  ObservableId flow_, pressure_drop_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::TurbulentOrifice, "hydraulic.turbulent_orifice")
