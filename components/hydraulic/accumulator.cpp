#include <cmath>

#include "components/common/smooth.hpp"
#include "components/hydraulic/fluid_properties.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Gas-charged accumulator; equations in kDescription (hpsim describe hydraulic.accumulator).
class Accumulator final : public ComponentBase<Accumulator> {
 public:
  static constexpr const char* kDescription =
      "Gas-charged accumulator (paper Eqs. 6-7), polytropic gas, optional inlet resistance.\n"
      "  charged (p > p_pre): p_gas = p, V_gas = V0 (p_pre/p)^(1/gamma)\n"
      "  empty  (p <= p_pre): p_gas = p_pre, V_gas = V0 (no oil beyond the dead volume)\n"
      "  V_liquid = V_dead + (V0 - V_gas)\n"
      "  q = (rho/rho0) (V_liquid/E(p) dp/dt + dV_liquid/dt)   (formulation volume: no rho/rho0)\n"
      "  inlet: p_a - p = (R_l + R_t |q|) q; with R_l = 0, |q| = sqrt(q^2 + q_t^2),\n"
      "         R_t q_t^2 = inlet_transition_pressure (linear below it);\n"
      "         p = p_a when both resistances are 0 (no variables p_inside, inlet_flow)\n"
      "The gas laws are joined C1 over the 0.1 % of p_pre above it: exactly empty up to p_pre\n"
      "(no event: a drained accumulator fed by a check valve sits at p_pre and would switch\n"
      "at every step). The oil's density, bulk_modulus and air_fraction default to the fluid's;\n"
      "give bulk_modulus and air_fraction: 0 for a constant-modulus oil in this accumulator.";

  explicit Accumulator(Builder& b) : storage_(b) {
    gas_volume_0_ = b.real("volume", "m^3", std::nullopt, Bounds::positive(),
                           "gas volume at precharge (accumulator size)");
    precharge_ = b.real("precharge", "Pa", std::nullopt, Bounds::positive(),
                        "gas precharge pressure (absolute)");
    gamma_ = b.real("gamma", "1", 1.4, Bounds::closed(1.0, 1.67),
                    "polytropic index (1: isothermal, 1.4: adiabatic)");
    dead_volume_ = b.real("dead_volume", "m^3", 1e-6, Bounds::positive(),
                          "liquid volume of the port and fittings");
    const double p0 = b.real("p0", "Pa", precharge_, Bounds::positive(),
                             "initial pressure (absolute); default: the precharge (empty)");
    b.default_shown_as("p0", "precharge");
    laminar_ = b.real("inlet_laminar_resistance", "Pa*s/m^3", 0.0, Bounds::non_negative(),
                      "R_l of the inlet, dp per flow (0: none)");
    turbulent_ = b.real("inlet_turbulent_resistance", "Pa*s^2/m^6", 0.0, Bounds::non_negative(),
                        "R_t of the inlet, dp per flow squared (0: none)");
    const double transition = b.real("inlet_transition_pressure", "Pa", 1e3, Bounds::positive(),
                                     "without laminar resistance: pressure drop below which "
                                     "the turbulent inlet law turns linear");
    // With a laminar part the law has a slope at q = 0 and needs no rounding.
    if (laminar_ == 0.0 && turbulent_ > 0.0) transition_flow_ = std::sqrt(transition / turbulent_);
    port_ = b.port("a", Domain::kHydraulic, "liquid port");
    b.across_start(port_, p0);
    b.across_nominal(port_, std::max(p0, 1e5));
    declare_pressure_range(b, port_);
    if (laminar_ > 0.0 || turbulent_ > 0.0) {
      inside_ = b.differential("p_inside", "Pa", p0, std::max(p0, 1e5),
                               "pressure inside, past the inlet resistance");
      declare_pressure_range(b, inside_);
      inlet_flow_ =
          b.algebraic("inlet_flow", "m^3/s", 0.0, 1e-4, "flow through the inlet resistance");
    } else {
      b.uses_across_derivative(port_);
    }
    gas_pressure_ = b.observable("gas_pressure", "Pa", "gas pressure");
    // The gas volume needs no range of its own: V0 (p_pre / p_gas)^(1/gamma) with
    // p_gas >= p_pre is positive for every finite pressure, which the ranges check.
    gas_volume_ = b.observable("gas_volume", "m^3", "gas volume");
    liquid_volume_ = b.observable("liquid_volume", "m^3", "liquid volume incl. dead volume");
    mass_ = b.observable("mass", "kg", "liquid mass");
    flow_ = b.observable("flow", "m^3/s", "flow into the accumulator");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const bool restricted = inside_.index >= 0;
    const S& p = restricted ? x.value(inside_) : x.across(port_);
    const S& dp_dt = restricted ? x.derivative(inside_) : x.across_derivative(port_);
    const double blend = 1e-3 * precharge_;
    const S charge = p - precharge_;
    const S gas_pressure = precharge_ + smooth_onset(charge, blend);
    const S gas_volume = gas_volume_0_ * pow(precharge_ / gas_pressure, 1.0 / gamma_);
    const S gas_volume_rate =
        -gas_volume / (gamma_ * gas_pressure) * smooth_onset_slope(charge, blend) * dp_dt;
    const S liquid_volume = dead_volume_ + (gas_volume_0_ - gas_volume);
    const S stored = storage_.flow(p, dp_dt, liquid_volume, -gas_volume_rate);
    S q = stored;
    if (restricted) {
      q = x.value(inlet_flow_);
      const S magnitude =
          transition_flow_ > 0.0 ? sqrt(q * q + transition_flow_ * transition_flow_) : abs(q);
      // The inlet law is solved for dp, not q: its Newton iterations stay well-conditioned
      // both when the port pressure is given and when its flow is (a pump on the port).
      x.set_residual(inlet_flow_, x.across(port_) - p - (laminar_ + turbulent_ * magnitude) * q);
      x.set_residual(inside_, stored - q);
    }
    x.add_through(port_, q);
    x.observe(gas_pressure_, gas_pressure);
    x.observe(gas_volume_, gas_volume);
    x.observe(liquid_volume_, liquid_volume);
    x.observe(mass_, storage_.mass(p, liquid_volume));
    x.observe(flow_, q);
  }

 private:
  FluidStorage storage_;
  double gas_volume_0_ = 0.0, precharge_ = 0.0, gamma_ = 1.4, dead_volume_ = 0.0;
  double laminar_ = 0.0, turbulent_ = 0.0, transition_flow_ = 0.0;
  PortId port_;
  VarId inside_, inlet_flow_;
  ObservableId gas_pressure_, gas_volume_, liquid_volume_, mass_, flow_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Accumulator, "hydraulic.accumulator")
