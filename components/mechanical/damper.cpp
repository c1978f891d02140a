#include "components/mechanical/tension.hpp"
#include "framework/registry.hpp"

namespace hpsim {

// Linear viscous damper between flanges a and b.
//   T = c (v_b - v_a)        tension, applied as +T at b and -T at a
class Damper final : public ComponentBase<Damper> {
 public:
  static constexpr const char* kDescription =
      "Linear viscous damper between flanges a and b.\n"
      "  T = c (v_b - v_a)       tension: resists the relative velocity";

  explicit Damper(Builder& b) {
    damping_ = b.real("damping", "N*s/m", std::nullopt, Bounds::non_negative(), "damping c");
    a_ = b.port("a", Domain::kTranslational, "flange a");
    b_ = b.port("b", Domain::kTranslational, "flange b");
    force_ = b.observable("force", "N", "tension");
    velocity_ = b.observable("velocity", "m/s", "relative velocity v_b - v_a");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S relative_velocity = x.across(b_) - x.across(a_);
    const S tension = damping_ * relative_velocity;
    apply_tension(x, a_, b_, tension);
    x.observe(force_, tension);
    x.observe(velocity_, relative_velocity);
  }

 private:
  double damping_ = 0.0;
  PortId a_, b_;
  ObservableId force_, velocity_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Damper, "translational.damper")
