// Pressure-dependent density and effective bulk modulus of a liquid with entrained air.
//
// A unit mass of fluid at absolute pressure p occupies (per unit volume at 1 atm, pa)
//   v(p) = [ exp(-(p - pa)/E_l) + alpha (pa / p_g)^(1/n) ] / (1 + alpha)
// (the liquid with constant bulk modulus E_l, plus the air bubbles compressed
// polytropically), so
//   rho(p) = rho0 / v(p),   E(p) = rho dp/drho = -v / (dv/dp)
//          = [exp(-(p-pa)/E_l) + alpha (pa/p_g)^(1/n)]
//            / [exp(-(p-pa)/E_l)/E_l + (alpha/n) pa^(1/n) p_g^(-(n+1)/n) dp_g/dp]
// For exp(.) ~ 1 this is the entrained-air law of Simscape's isothermal liquid. The gas
// pressure p_g = (p + sqrt(p^2 + p_v^2)) / 2 equals p above the vapour pressure p_v and
// stays positive below it, so the fluid becomes very compliant instead of reaching a
// negative absolute pressure.
//
// Through variables in hydraulic nets are flows at reference density (mass flow / rho0),
// so a volume V at pressure p stores mass rho(p) V and a closed circuit conserves
// sum rho(p_i) V_i exactly. Chamber balance (paper Eq. 8):
//   q_in = (rho(p)/rho0) (V / E(p) dp/dt + dV/dt)
// A restriction whose volume flow at density rho is Q(rho) passes (rho/rho0) Q(rho), with
// rho at the mean of its two pressures.
#pragma once

#include <string>

#include "framework/core/component.hpp"
#include "framework/core/dual.hpp"
#include "framework/core/fluid.hpp"

namespace hpsim {

// The physical range of a pressure that this fluid model carries: absolute and above 0.
// Between 0 and the vapour pressure the liquid cavitates, which the model represents as a
// very compliant fluid; below 0 Pa it describes nothing.
template <class Target>
void declare_pressure_range(Builder& b, Target pressure) {
  b.range(pressure, Bounds::positive(), 0.0,
          "absolute pressure: the fluid model cavitates below its vapour pressure and has no "
          "meaning below 0 Pa");
}

class FluidProperties {
 public:
  // Reads the fluid properties a component uses (each defaults to the netlist's fluid).
  explicit FluidProperties(Builder& b)
      : density_(b.fluid_real("density", "density", "kg/m^3", Bounds::positive(),
                              "density at atmospheric pressure")),
        bulk_modulus_(b.fluid_real("bulk_modulus", "bulk_modulus", "Pa", Bounds::positive(),
                                   "bulk modulus of the liquid")),
        air_fraction_(b.fluid_real("air_fraction", "air_fraction", "1", Bounds::closed(0.0, 1.0),
                                   "entrained air per liquid volume at 1 atm")),
        polytropic_index_(b.fluid_real("polytropic_index", "polytropic_index", "1",
                                       Bounds::closed(1.0, 1.67), "polytropic index of the air")),
        vapour_pressure_(b.fluid_real("vapour_pressure", "vapour_pressure", "Pa",
                                      Bounds::positive(), "vapour pressure (absolute)")) {}

  double reference_density() const { return density_; }

  // rho(p) / rho0
  template <class S>
  S density_ratio(const S& p) const {
    return (1.0 + air_fraction_) / specific_volume_terms(p);
  }

  // E(p)
  template <class S>
  S effective_bulk_modulus(const S& p) const {
    const S liquid = liquid_term(p);
    const S root = sqrt(p * p + vapour_pressure_ * vapour_pressure_);
    const S gas_pressure = 0.5 * (p + root);
    const S gas = gas_term(gas_pressure);
    const S gas_compliance = gas / (polytropic_index_ * gas_pressure) * 0.5 * (1.0 + p / root);
    return (liquid + gas) / (liquid / bulk_modulus_ + gas_compliance);
  }

  // Flow at reference density through a restriction between p_a and p_b whose volume flow
  // at density rho is volume_flow(rho): (rho/rho0) volume_flow(rho), rho = rho((p_a + p_b)/2).
  template <class S, class VolumeFlow>
  S restriction_flow(const S& p_a, const S& p_b, const VolumeFlow& volume_flow) const {
    const S ratio = density_ratio(0.5 * (p_a + p_b));
    return ratio * volume_flow(S(density_ * ratio));
  }

  // Fluid mass in a volume V at pressure p.
  template <class S>
  S mass(const S& p, const S& volume) const {
    return density_ * density_ratio(p) * volume;
  }

 private:
  template <class S>
  S liquid_term(const S& p) const {
    return exp(-(p - kAtmosphericPressure) / bulk_modulus_);
  }
  template <class S>
  S gas_term(const S& gas_pressure) const {
    return air_fraction_ * pow(kAtmosphericPressure / gas_pressure, 1.0 / polytropic_index_);
  }
  // (1 + alpha) v(p): the liquid and air volumes of the mass that fills (1 + alpha) at 1 atm.
  template <class S>
  S specific_volume_terms(const S& p) const {
    const S gas_pressure = 0.5 * (p + sqrt(p * p + vapour_pressure_ * vapour_pressure_));
    return liquid_term(p) + gas_term(gas_pressure);
  }

  double density_;
  double bulk_modulus_;
  double air_fraction_;
  double polytropic_index_;
  double vapour_pressure_;
};

// The fluid balance of a storage element (chamber, cylinder chamber, accumulator, line
// node), chosen by its parameter `formulation`:
//   mass:   q = (rho(p)/rho0) (V/E(p) dp/dt + dV/dt)  flows at reference density: a closed
//           circuit conserves its fluid mass sum rho(p_i) V_i exactly
//   volume: q = V/E(p) dp/dt + dV/dt, i.e. dp/dt = E/V (q - dV/dt), the volume balance of
//           classic 1-D tools: rho(p) V then grows by rho(p) q instead of rho0 q (0.7 %
//           more at 100 bar), so fluid moved to a lower pressure does not expand
class FluidStorage {
 public:
  explicit FluidStorage(Builder& b)
      : fluid_(b),
        conserves_volume_(b.choice("formulation", {"mass", "volume"}, std::string("mass"),
                                   "fluid balance: mass (rho(p) V conserved) or volume "
                                   "(dp/dt = E/V (q - dV/dt), as classic tools)") == "volume") {}

  const FluidProperties& fluid() const { return fluid_; }

  // The flow into a volume V(t) at pressure p, per the formulation.
  template <class S>
  S flow(const S& p, const S& dp_dt, const S& volume, const S& dvolume_dt) const {
    const S volume_flow = volume / fluid_.effective_bulk_modulus(p) * dp_dt + dvolume_dt;
    return conserves_volume_ ? volume_flow : fluid_.density_ratio(p) * volume_flow;
  }

  // Fluid mass rho(p) V (conserved by the mass formulation only).
  template <class S>
  S mass(const S& p, const S& volume) const {
    return fluid_.mass(p, volume);
  }

 private:
  FluidProperties fluid_;
  bool conserves_volume_ = false;
};

}  // namespace hpsim
