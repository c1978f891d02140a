#include <cmath>

#include "components/common/smooth.hpp"
#include "components/hydraulic/fluid_properties.hpp"
#include "framework/registry.hpp"

namespace hpsim {

// Gas-charged (hydro-pneumatic) accumulator (paper Eqs. 6-7).
//   charged (p > p_pre): p_gas = p,  V_gas = V0 (p_pre / p)^(1/gamma)
//   empty   (p <= p_pre): p_gas = p_pre, V_gas = V0 (the separator rests on its stop)
//   V_liquid = V_dead + V0 - V_gas;  q_in = (rho/rho0) (V_liquid / E(p) dp/dt + dV_liquid/dt)
// The two laws are joined C1 over 0.1 % of the precharge around p_pre. An event there
// would chatter: an accumulator drained to its stop while a check valve still feeds it
// sits on p = p_pre, switching at every step.
class Accumulator final : public ComponentBase<Accumulator> {
 public:
  static constexpr const char* kDescription =
      "Gas-charged accumulator (paper Eqs. 6-7), polytropic gas.\n"
      "  charged (p > p_pre): p_gas = p, V_gas = V0 (p_pre/p)^(1/gamma)\n"
      "  empty  (p <= p_pre): p_gas = p_pre, V_gas = V0 (empty of liquid)\n"
      "  V_liquid = V_dead + V0 - V_gas\n"
      "  q_in = (rho/rho0) (V_liquid/E(p) dp/dt + dV_liquid/dt)\n"
      "The two laws are joined C1 over 0.1 % of p_pre (no event: a drained accumulator\n"
      "fed by a check valve sits at p_pre and would switch at every step).";

  explicit Accumulator(Builder& b) : fluid_(b) {
    gas_volume_0_ = b.real("volume", "m^3", std::nullopt, Bounds::positive(),
                           "gas volume at precharge (accumulator size)");
    precharge_ = b.real("precharge", "Pa", std::nullopt, Bounds::positive(),
                        "gas precharge pressure (absolute)");
    gamma_ = b.real("gamma", "1", 1.4, Bounds::closed(1.0, 1.67),
                    "polytropic index (1: isothermal, 1.4: adiabatic)");
    dead_volume_ = b.real("dead_volume", "m^3", 1e-6, Bounds::positive(),
                          "liquid volume of the port and fittings");
    const double p0 =
        b.real("p0", "Pa", precharge_, Bounds::positive(), "initial pressure (absolute)");
    port_ = b.port("a", Domain::kHydraulic, "liquid port");
    b.uses_across_derivative(port_);
    b.across_start(port_, p0);
    b.across_nominal(port_, std::max(p0, 1e5));
    gas_pressure_ = b.observable("gas_pressure", "Pa", "gas pressure");
    gas_volume_ = b.observable("gas_volume", "m^3", "gas volume");
    // The gas volume needs no range of its own: V0 (p_pre / p_gas)^(1/gamma) with
    // p_gas >= p_pre is positive for every finite pressure, which this range checks.
    declare_pressure_range(b, port_);
    liquid_volume_ = b.observable("liquid_volume", "m^3", "liquid volume incl. dead volume");
    mass_ = b.observable("mass", "kg", "liquid mass");
    flow_ = b.observable("flow", "m^3/s", "flow into the accumulator");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& p = x.across(port_);
    const S& dp_dt = x.across_derivative(port_);
    const double blend = 1e-3 * precharge_;
    const S shifted = p - precharge_ + 0.5 * blend;
    const S gas_pressure = precharge_ + smooth_ramp(shifted, blend);
    const S gas_volume = gas_volume_0_ * pow(precharge_ / gas_pressure, 1.0 / gamma_);
    const S gas_volume_rate =
        -gas_volume / (gamma_ * gas_pressure) * smooth_ramp_slope(shifted, blend) * dp_dt;
    const S liquid_volume = dead_volume_ + gas_volume_0_ - gas_volume;
    const S q = fluid_.storage_flow(p, dp_dt, liquid_volume, -gas_volume_rate);
    x.add_through(port_, q);
    x.observe(gas_pressure_, gas_pressure);
    x.observe(gas_volume_, gas_volume);
    x.observe(liquid_volume_, liquid_volume);
    x.observe(mass_, fluid_.mass(p, liquid_volume));
    x.observe(flow_, q);
  }

 private:
  FluidProperties fluid_;
  double gas_volume_0_ = 0.0, precharge_ = 0.0, gamma_ = 1.4, dead_volume_ = 0.0;
  PortId port_;
  ObservableId gas_pressure_, gas_volume_, liquid_volume_, mass_, flow_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Accumulator, "hydraulic.accumulator")
