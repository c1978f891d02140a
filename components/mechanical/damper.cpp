#include "components/mechanical/axis.hpp"
#include "components/mechanical/tension.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Linear damper; equations in kDescription (translational.damper, rotational.damper).
template <class Axis>
class LinearDamper final : public ComponentBase<LinearDamper<Axis>> {
 public:
  static constexpr const char* kDescription =
      Axis::kHasGravity ? "Linear viscous damper between flanges a and b.\n"
                          "  T = c (v_b - v_a)       tension: resists the relative velocity"
                        : "Linear rotational damper between flanges a and b.\n"
                          "  T = c (w_b - w_a)       torque: resists the relative speed";

  explicit LinearDamper(Builder& b) {
    damping_ =
        b.real("damping", Axis::kDampingUnit, std::nullopt, Bounds::non_negative(), "damping c");
    a_ = b.port("a", Axis::kDomain, "flange a");
    b_ = b.port("b", Axis::kDomain, "flange b");
    effort_ = b.observable(Axis::kEffort, Axis::kEffortUnit, "tension");
    velocity_ = b.observable("velocity", Axis::kVelocityUnit, "relative velocity b - a");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S relative_velocity = x.across(b_) - x.across(a_);
    const S tension = damping_ * relative_velocity;
    apply_tension(x, a_, b_, tension);
    x.observe(effort_, tension);
    x.observe(velocity_, relative_velocity);
  }

 private:
  double damping_ = 0.0;
  PortId a_, b_;
  ObservableId effort_, velocity_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::LinearDamper<hpsim::TranslationalAxis>, "translational.damper")
HPSIM_REGISTER_COMPONENT(hpsim::LinearDamper<hpsim::RotationalAxis>, "rotational.damper")
