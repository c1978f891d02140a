#include "components/mechanical/tension.hpp"
#include "framework/registry.hpp"

namespace hpsim {

// Linear spring between flanges a and b.
//   d(s)/dt = v_b - v_a      s: extension from the free length
//   T = k s + f0             tension, applied as +T at b and -T at a
class Spring final : public ComponentBase<Spring> {
 public:
  static constexpr const char* kDescription =
      "Linear spring between flanges a and b.\n"
      "  ds/dt = v_b - v_a       s: extension from the free length\n"
      "  T = k s + f0            tension: pulls a and b together when positive";

  explicit Spring(Builder& b) {
    stiffness_ = b.real("stiffness", "N/m", std::nullopt, Bounds::non_negative(), "stiffness k");
    preload_ = b.real("preload", "N", 0.0, Bounds::any(), "tension f0 at zero extension");
    const double s0 = b.real("s0", "m", 0.0, Bounds::any(), "initial extension");
    a_ = b.port("a", Domain::kTranslational, "flange a");
    b_ = b.port("b", Domain::kTranslational, "flange b");
    extension_ = b.differential("s", "m", s0, 0.01, "extension from the free length");
    force_ = b.observable("force", "N", "tension");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S tension = stiffness_ * x.value(extension_) + preload_;
    apply_tension(x, a_, b_, tension);
    x.set_residual(extension_, x.derivative(extension_) - (x.across(b_) - x.across(a_)));
    x.observe(force_, tension);
  }

 private:
  double stiffness_ = 0.0;
  double preload_ = 0.0;
  PortId a_, b_;
  VarId extension_;
  ObservableId force_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Spring, "translational.spring")
