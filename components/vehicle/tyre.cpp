#include <cmath>

#include "components/vehicle/vertical_contact.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Tyre with slip forces; equations in kDescription (hpsim describe vehicle.tyre).
// Rolling resistance is a moment on the wheel because the load acts ahead of the hub; the
// slip force that moment calls up is what slows the vehicle.
class Tyre final : public ContactComponent<Tyre> {
 public:
  static constexpr const char* kDescription =
      "Tyre with vertical contact (lift-off) and slip forces (paper Eqs. 27-29, 33).\n"
      "  Vcx = Vx cos d + Vy sin d,  Vcy = -Vx sin d + Vy cos d   (d: steer angle)\n"
      "  kappa = (w R - Vcx)/|Vcx|_s,  alpha = atan(Vcy/|Vcx|_s),  |Vcx|_s = sqrt(Vcx^2 + v_s^2)\n"
      "  linear: Fxw = Cx kappa, Fyw = -Ca alpha\n"
      "  dugoff: Fxw = f Cx kappa, Fyw = -f Ca tan(alpha), f = lambda (2 - lambda) for\n"
      "    lambda < 1 (else 1), lambda = mu Fz / (2 sqrt((Cx kappa)^2 + (Ca tan(alpha))^2))\n"
      "  torque on the wheel -R (Fxw + f_r Fz tanh(w R/v_s))  (rolling resistance: a moment)\n"
      "  Fx = Fxw cos d - Fyw sin d, Fy = Fxw sin d + Fyw cos d on the hub's x and y nets\n"
      "  vertical: as vehicle.tyre_vertical (damping_on relative: c on z_road' - v_hub, from "
      "road_rate)";

  explicit Tyre(Builder& b) : ContactComponent(b) {
    radius_ = b.real("radius", "m", std::nullopt, Bounds::positive(), "effective rolling radius");
    longitudinal_stiffness_ = b.real("longitudinal_stiffness", "N", std::nullopt,
                                     Bounds::positive(), "Cx: force per unit slip ratio");
    cornering_stiffness_ = b.real("cornering_stiffness", "N/rad", std::nullopt, Bounds::positive(),
                                  "C_alpha: force per unit slip angle");
    dugoff_ = b.choice("model", {"linear", "dugoff"}, "dugoff", "slip force law") == "dugoff";
    friction_ = b.real("friction", "1", 0.9, Bounds::positive(), "road friction coefficient mu");
    rolling_resistance_ = b.real("rolling_resistance", "1", 0.006, Bounds::non_negative(),
                                 "rolling resistance coefficient f_r");
    slip_velocity_ = b.real("slip_velocity", "m/s", 0.5, Bounds::positive(),
                            "v_s: regularizes the slips near standstill");
    longitudinal_ = b.port("x", Domain::kTranslational, "hub, along the body's x axis");
    lateral_ = b.port("y", Domain::kTranslational, "hub, along the body's y axis");
    spin_ = b.port("spin", Domain::kRotational, "wheel rotation");
    steer_ = b.signal_input("steer", "steer angle", true);
    b.signal_unit(steer_, "rad");
    force_x_ = b.observable("fx", "N", "longitudinal force on the body (body axes)");
    force_y_ = b.observable("fy", "N", "lateral force on the body (body axes)");
    load_ = contact_.declare_load(b);
    load_change_ = b.observable("load_change", "N", "tyre load minus the static load");
    energy_ = b.observable("energy", "J", "energy in the tyre's radial spring");
    slip_ratio_ = b.observable("slip_ratio", "1", "longitudinal slip kappa");
    slip_angle_ = b.observable("slip_angle", "rad", "slip angle alpha");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S load = contact_.apply(x);
    const S steer = x.connected(steer_) ? S(x.signal(steer_)) : S(0.0);
    const S cos_d = cos(steer), sin_d = sin(steer);
    const S vx = x.across(longitudinal_), vy = x.across(lateral_);
    const S contact_x = vx * cos_d + vy * sin_d;
    const S contact_y = -vx * sin_d + vy * cos_d;
    const S speed = sqrt(contact_x * contact_x + slip_velocity_ * slip_velocity_);
    const S kappa = (x.across(spin_) * radius_ - contact_x) / speed;
    const S tan_alpha = contact_y / speed;
    S longitudinal = longitudinal_stiffness_ * kappa;
    S lateral =
        dugoff_ ? -cornering_stiffness_ * tan_alpha : -cornering_stiffness_ * atan(tan_alpha);
    // A tyre pulled off the road (negative load while the contact law still holds) has no
    // grip and no rolling resistance.
    const S grip_load = load > 0.0 ? load : S(0.0);
    if (dugoff_) {
      const S demand = sqrt(longitudinal * longitudinal + lateral * lateral);
      if (demand > 1e-9) {
        const S lambda = friction_ * grip_load / (2.0 * demand);
        if (lambda < 1.0) {
          const S scale = lambda * (2.0 - lambda);
          longitudinal = longitudinal * scale;
          lateral = lateral * scale;
        }
      }
    }
    const S rim_speed = x.across(spin_) * radius_;
    const S rolling = rolling_resistance_ * grip_load * tanh(rim_speed / slip_velocity_);
    const S fx = longitudinal * cos_d - lateral * sin_d;
    const S fy = longitudinal * sin_d + lateral * cos_d;
    x.add_through(longitudinal_, -fx);
    x.add_through(lateral_, -fy);
    x.add_through(spin_, radius_ * (longitudinal + rolling));
    x.observe(force_x_, fx);
    x.observe(force_y_, fy);
    x.observe(load_, load);
    x.observe(load_change_, contact_.load_change(x, load));
    x.observe(energy_, contact_.energy(x));
    x.observe(slip_ratio_, kappa);
    x.observe(slip_angle_, atan(tan_alpha));
  }

 private:
  double radius_ = 0.0, longitudinal_stiffness_ = 0.0, cornering_stiffness_ = 0.0;
  bool dugoff_ = true;
  double friction_ = 0.9, rolling_resistance_ = 0.0, slip_velocity_ = 0.5;
  PortId longitudinal_, lateral_, spin_, steer_;
  ObservableId force_x_, force_y_, load_, load_change_, slip_ratio_, slip_angle_, energy_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Tyre, "vehicle.tyre")
