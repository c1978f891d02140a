#include <numbers>

#include "components/common/smooth.hpp"
#include "components/hydraulic/fluid_properties.hpp"
#include "components/mechanical/tension.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Single-rod cylinder; equations in kDescription (hpsim describe hydraulic.cylinder).
// Its force is positive when it resists extension so that rebound forces are positive in
// F-V plots.
class Cylinder final : public ComponentBase<Cylinder> {
 public:
  static constexpr const char* kDescription =
      "Double-acting single-rod cylinder / damper body (paper Eq. 1, corrected sign).\n"
      "  z: extension from mid-stroke, dz/dt = v_rod - v_body\n"
      "  V_r = V_dead_r + A_r (L/2 - z)    rebound chamber (annulus, A_r = pi (D^2 - d^2)/4)\n"
      "  V_c = V_dead_c + A_c (L/2 + z)    compression chamber (piston, A_c = pi D^2/4;\n"
      "                                    A_c = A_r with through_rod)\n"
      "  q_r = (rho/rho0)(V_r/E dp_r/dt - A_r dz/dt), q_c = (rho/rho0)(V_c/E dp_c/dt + A_c dz/dt)\n"
      "  (formulation volume: without the factors rho/rho0, dp/dt = E/V (q - dV/dt))\n"
      "  force T = p_r A_r - p_c A_c + p_atm (A_c - A_r) + c_v dz/dt + F_c tanh(dz/dt / v_s)\n"
      "          + end stops (Hunt-Crossley: k e (1 + alpha de/dt), e = penetration past L/2)\n"
      "  T > 0 pulls rod and body together (resists extension); applied -T at rod, +T at body.";

  explicit Cylinder(Builder& b) : storage_(b) {
    const double piston = b.real("piston_diameter", "m", std::nullopt, Bounds::positive(),
                                 "piston (bore) diameter D");
    const double rod =
        b.real("rod_diameter", "m", std::nullopt, Bounds::positive(), "rod diameter d");
    b.require(rod < piston, "rod_diameter", "rod diameter must be smaller than the piston's");
    const bool through_rod =
        b.boolean("through_rod", false, "rod on both sides: both chambers are annuli");
    annulus_area_ = std::numbers::pi / 4.0 * (piston * piston - rod * rod);
    piston_area_ = through_rod ? annulus_area_ : std::numbers::pi / 4.0 * piston * piston;
    stroke_ = b.real("stroke", "m", std::nullopt, Bounds::positive(), "full stroke L");
    dead_rebound_ = b.real("dead_volume_rebound", "m^3", 50e-6, Bounds::positive(),
                           "rebound chamber volume at full extension");
    dead_compression_ = b.real("dead_volume_compression", "m^3", 50e-6, Bounds::positive(),
                               "compression chamber volume at full compression");
    const double z0 = b.real("z0", "m", 0.0, Bounds::any(), "initial extension from mid-stroke");
    b.require(std::fabs(z0) <= 0.5 * stroke_, "z0",
              "must lie within the stroke (|z0| <= stroke / 2)");
    const double p0 = b.real("p0", "Pa", kAtmosphericPressure, Bounds::positive(),
                             "initial pressure of both chambers (absolute)");
    viscous_friction_ = b.real("viscous_friction", "N*s/m", 0.0, Bounds::non_negative(),
                               "seal friction per unit velocity");
    coulomb_friction_ =
        b.real("coulomb_friction", "N", 0.0, Bounds::non_negative(), "seal Coulomb friction");
    stiction_velocity_ = b.real("friction_velocity", "m/s", 1e-3, Bounds::positive(),
                                "velocity over which Coulomb friction builds up");
    stop_stiffness_ =
        b.real("stop_stiffness", "N/m", 1e8, Bounds::non_negative(), "end-stop contact stiffness");
    stop_damping_ = b.real("stop_damping", "s/m", 0.5, Bounds::non_negative(),
                           "end-stop Hunt-Crossley damping coefficient");
    const double stop_tolerance =
        b.real("stop_tolerance", "m", 1e-3, Bounds::non_negative(),
               "how far the stroke may pass an end stop before it counts as out of range");
    rod_ = b.port("rod", Domain::kTranslational, "rod end (moves +z when extending)");
    body_ = b.port("body", Domain::kTranslational, "housing end");
    rebound_ = b.port("rebound", Domain::kHydraulic, "rebound chamber (annulus side)");
    compression_ = b.port("compression", Domain::kHydraulic, "compression chamber (piston side)");
    for (PortId chamber : {rebound_, compression_}) {
      b.uses_across_derivative(chamber);
      b.across_start(chamber, p0);
      b.across_nominal(chamber, std::max(p0, 1e5));
    }
    extension_ = b.differential("z", "m", z0, 0.01, "extension from mid-stroke");
    for (PortId chamber : {rebound_, compression_}) declare_pressure_range(b, chamber);
    b.range(extension_, Bounds::closed(-0.5 * stroke_, 0.5 * stroke_), stop_tolerance,
            "the stroke ends at the end stops; pressed further into one, a stop carries "
            "forces it is not made for and a chamber volume goes to 0",
            "|z| <= L/2 (within stop_tolerance)");
    force_ = b.observable("force", "N", "damper force (positive resisting extension)");
    hydraulic_force_ = b.observable("hydraulic_force", "N", "p_r A_r - p_c A_c + p_atm A_rod");
    velocity_ = b.observable("velocity", "m/s", "extension velocity dz/dt");
    volume_rebound_ = b.observable("volume_rebound", "m^3", "rebound chamber volume");
    volume_compression_ = b.observable("volume_compression", "m^3", "compression chamber volume");
    mass_ = b.observable("mass", "kg", "fluid mass in both chambers");
    flow_rebound_ = b.observable("flow_rebound", "m^3/s",
                                 "sum of the flows into the rebound chamber from its port");
    flow_compression_ = b.observable("flow_compression", "m^3/s",
                                     "sum of the flows into the compression chamber from its port");
    travel_ = b.observable("travel", "m", "extension since the start (after any settling)");
    start_extension_ = b.mode("start_extension", z0, "extension at the start");
  }

  void initialize_modes(const LocalState& x, Modes& modes) const override {
    modes.set(start_extension_, x.value(extension_));
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& z = x.value(extension_);
    const S z_rate = x.across(rod_) - x.across(body_);
    const S& p_r = x.across(rebound_);
    const S& p_c = x.across(compression_);
    const S volume_r = dead_rebound_ + annulus_area_ * (0.5 * stroke_ - z);
    const S volume_c = dead_compression_ + piston_area_ * (0.5 * stroke_ + z);
    const S inflow_r =
        storage_.flow(p_r, x.across_derivative(rebound_), volume_r, S(-annulus_area_ * z_rate));
    const S inflow_c =
        storage_.flow(p_c, x.across_derivative(compression_), volume_c, S(piston_area_ * z_rate));
    x.add_through(rebound_, inflow_r);
    x.add_through(compression_, inflow_c);
    x.observe(flow_rebound_, inflow_r);
    x.observe(flow_compression_, inflow_c);
    const S hydraulic = p_r * annulus_area_ - p_c * piston_area_ +
                        kAtmosphericPressure * (piston_area_ - annulus_area_);
    const S friction =
        viscous_friction_ * z_rate + coulomb_friction_ * tanh(z_rate / stiction_velocity_);
    const S stops = stop_force(z - 0.5 * stroke_, z_rate) - stop_force(-z - 0.5 * stroke_, -z_rate);
    const S tension = hydraulic + friction + stops;
    apply_tension(x, body_, rod_, tension);
    x.set_residual(extension_, x.derivative(extension_) - z_rate);
    x.observe(force_, tension);
    x.observe(hydraulic_force_, hydraulic);
    x.observe(velocity_, z_rate);
    x.observe(volume_rebound_, volume_r);
    x.observe(volume_compression_, volume_c);
    x.observe(mass_, storage_.mass(p_r, volume_r) + storage_.mass(p_c, volume_c));
    x.observe(travel_, z - x.mode(start_extension_));
  }

 private:
  // Contact force of a stop penetrated by `penetration` (> 0) at rate `rate`; zero
  // outside contact and never pulling.
  template <class S>
  S stop_force(const S& penetration, const S& rate) const {
    constexpr double kContactWidth = 1e-4;  // m over which contact stiffness builds up
    const S contact = smooth_ramp(penetration, kContactWidth);
    if (contact <= 0.0) return S(0.0);
    return stop_stiffness_ * contact * smooth_ramp(1.0 + stop_damping_ * rate, 0.1);
  }

  FluidStorage storage_;
  double piston_area_ = 0.0, annulus_area_ = 0.0, stroke_ = 0.0;
  double dead_rebound_ = 0.0, dead_compression_ = 0.0;
  double viscous_friction_ = 0.0, coulomb_friction_ = 0.0, stiction_velocity_ = 0.0;
  double stop_stiffness_ = 0.0, stop_damping_ = 0.0;
  PortId rod_, body_, rebound_, compression_;
  VarId extension_;
  ObservableId force_, hydraulic_force_, velocity_, volume_rebound_, volume_compression_, mass_;
  ObservableId travel_, flow_rebound_, flow_compression_;
  ModeId start_extension_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Cylinder, "hydraulic.cylinder")
