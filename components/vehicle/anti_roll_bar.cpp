#include "components/mechanical/tension.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Anti-roll bar; equations in kDescription (hpsim describe vehicle.anti_roll_bar).
// With track = 2d, F is Eq. 26's F_ar = k_ar/(2d) (phi_body - phi_axle).
class AntiRollBar final : public ComponentBase<AntiRollBar> {
 public:
  static constexpr const char* kDescription =
      "Anti-roll bar between the sides of an axle (paper Eq. 26).\n"
      "  d(twist)/dt = ((v_bL - v_wL) - (v_bR - v_wR)) / track\n"
      "  F = k_ar twist / track: tension +F between body and wheel on the left, -F on the right";

  explicit AntiRollBar(Builder& b) {
    stiffness_ = b.real("stiffness", "N*m/rad", std::nullopt, Bounds::non_negative(),
                        "torsional stiffness k_ar");
    track_ = b.real("track", "m", std::nullopt, Bounds::positive(),
                    "distance between the two links (2d)");
    left_body_ = b.port("left_body", Domain::kTranslational, "body side, left");
    left_wheel_ = b.port("left_wheel", Domain::kTranslational, "wheel side, left");
    right_body_ = b.port("right_body", Domain::kTranslational, "body side, right");
    right_wheel_ = b.port("right_wheel", Domain::kTranslational, "wheel side, right");
    twist_ = b.differential("twist", "rad", 0.0, 0.01, "bar twist");
    force_ = b.observable("force", "N", "link force on the left (tension)");
    energy_ = b.observable("energy", "J", "energy in the bar, k_ar twist^2 / 2");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S left = x.across(left_body_) - x.across(left_wheel_);
    const S right = x.across(right_body_) - x.across(right_wheel_);
    x.set_residual(twist_, x.derivative(twist_) - (left - right) / track_);
    const S force = stiffness_ * x.value(twist_) / track_;
    apply_tension(x, left_wheel_, left_body_, force);
    apply_tension(x, right_wheel_, right_body_, S(-force));
    x.observe(force_, force);
    x.observe(energy_, 0.5 * stiffness_ * x.value(twist_) * x.value(twist_));
  }

 private:
  double stiffness_ = 0.0, track_ = 0.0;
  PortId left_body_, left_wheel_, right_body_, right_wheel_;
  VarId twist_;
  ObservableId force_, energy_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::AntiRollBar, "vehicle.anti_roll_bar")
