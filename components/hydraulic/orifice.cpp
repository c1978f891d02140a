#include <numbers>

#include "components/hydraulic/fluid_properties.hpp"
#include "components/hydraulic/turbulent_flow.hpp"
#include "components/hydraulic/two_port.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Flow-number orifice; equations in kDescription (hpsim describe hydraulic.orifice).
class Orifice final : public ComponentBase<Orifice> {
 public:
  static constexpr const char* kDescription =
      "Orifice with the flow-number law (paper Eqs. 2-5), flow from a to b.\n"
      "  q = (rho/rho0) Cq A sqrt(2|dp|/rho) sign(dp),  dp = p_a - p_b\n"
      "  Cq = Cq_max tanh(2 lambda / lambda_crit),  lambda = D_h sqrt(2|dp|/rho) / nu\n"
      "  A = pi d^2/4, D_h = 4A/P_w = d; rho = rho(p_mean) from the fluid model\n"
      "Laminar (q ~ dp) at small lambda, turbulent (q ~ sqrt|dp|) above lambda_crit; smooth\n"
      "through dp = 0 with no event.";

  explicit Orifice(Builder& b) : fluid_(b) {
    diameter_ = b.real("diameter", "m", std::nullopt, Bounds::positive(), "orifice diameter");
    area_ = std::numbers::pi / 4.0 * diameter_ * diameter_;
    cq_max_ = b.real("cq_max", "1", 0.7, Bounds::open_closed(0.0, 1.0),
                     "discharge coefficient at high flow number");
    lambda_crit_ = b.real("lambda_crit", "1", 1000.0, Bounds::positive(), "critical flow number");
    viscosity_ =
        b.fluid_real("viscosity", "viscosity", "m^2/s", Bounds::positive(), "kinematic viscosity");
    a_ = b.port("a", Domain::kHydraulic, "inlet (positive flow leaves a)");
    b_ = b.port("b", Domain::kHydraulic, "outlet");
    flow_ = b.observable("flow", "m^3/s", "flow from a to b (at reference density)");
    pressure_drop_ = b.observable("dp", "Pa", "pressure drop p_a - p_b");
    flow_number_ = b.observable("flow_number", "1", "flow number lambda");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S dp = pressure_drop(x, a_, b_);
    const S q = fluid_.restriction_flow(x.across(a_), x.across(b_), [&](const S& density) {
      return flow_number_orifice_flow(dp, density, area_, diameter_, cq_max_, lambda_crit_,
                                      viscosity_);
    });
    apply_flow(x, a_, b_, q);
    x.observe(flow_, q);
    x.observe(pressure_drop_, dp);
    if (x.observing()) {
      const double mean_pressure = 0.5 * (value_of(x.across(a_)) + value_of(x.across(b_)));
      const double density = fluid_.reference_density() * fluid_.density_ratio(mean_pressure);
      x.observe(flow_number_,
                diameter_ / viscosity_ * std::sqrt(2.0 * std::fabs(value_of(dp)) / density));
    }
  }

 private:
  FluidProperties fluid_;
  double diameter_ = 0.0, area_ = 0.0, cq_max_ = 0.0, lambda_crit_ = 0.0, viscosity_ = 0.0;
  PortId a_, b_;
  ObservableId flow_, pressure_drop_, flow_number_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Orifice, "hydraulic.orifice")
