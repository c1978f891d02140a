#include "components/mechanical/axis.hpp"
#include "components/mechanical/tension.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Linear spring; equations in kDescription (translational.spring, rotational.spring).
template <class Axis>
class LinearSpring final : public ComponentBase<LinearSpring<Axis>> {
 public:
  static constexpr const char* kDescription =
      Axis::kHasGravity
          ? "Linear spring between flanges a and b.\n"
            "  ds/dt = v_b - v_a       s: extension from the free length\n"
            "  T = k s + f0            tension: pulls a and b together when positive\n"
            "  travel = s - s(t0): deflection since the start (after any static solve)"
          : "Linear torsion spring between flanges a and b.\n"
            "  d(angle)/dt = w_b - w_a  angle: twist from the free position\n"
            "  T = k angle + f0          torque: turns a and b together when positive";

  explicit LinearSpring(Builder& b) {
    stiffness_ = b.real("stiffness", Axis::kStiffnessUnit, std::nullopt, Bounds::non_negative(),
                        "stiffness k");
    preload_ =
        b.real("preload", Axis::kEffortUnit, 0.0, Bounds::any(), "tension f0 at zero deflection");
    const double s0 = b.real(std::string(Axis::kDeflection) + "0", Axis::kPositionUnit, 0.0,
                             Bounds::any(), "initial deflection");
    a_ = b.port("a", Axis::kDomain, "flange a");
    b_ = b.port("b", Axis::kDomain, "flange b");
    deflection_ = b.differential(Axis::kDeflection, Axis::kPositionUnit, s0,
                                 0.1 * Axis::kPositionNominal, "deflection from the free length");
    b.free_at_rest(deflection_);
    effort_ = b.observable(Axis::kEffort, Axis::kEffortUnit, "tension");
    travel_ = b.observable("travel", Axis::kPositionUnit, "deflection since the start");
    energy_ = b.observable("energy", "J", "stored energy k s^2 / 2 + f0 s");
    start_deflection_ = b.mode("start_deflection", s0, "deflection at the start");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S tension = stiffness_ * x.value(deflection_) + preload_;
    apply_tension(x, a_, b_, tension);
    x.set_residual(deflection_, x.derivative(deflection_) - (x.across(b_) - x.across(a_)));
    x.observe(effort_, tension);
    x.observe(travel_, x.value(deflection_) - x.mode(start_deflection_));
    const S& s = x.value(deflection_);
    x.observe(energy_, 0.5 * stiffness_ * s * s + preload_ * s);
  }

  // The start deflection may come from the static-equilibrium solve.
  void initialize_modes(const LocalState& x, Modes& modes) const override {
    modes.set(start_deflection_, x.value(deflection_));
  }

 private:
  double stiffness_ = 0.0;
  double preload_ = 0.0;
  PortId a_, b_;
  VarId deflection_;
  ObservableId effort_, travel_, energy_;
  ModeId start_deflection_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::LinearSpring<hpsim::TranslationalAxis>, "translational.spring")
HPSIM_REGISTER_COMPONENT(hpsim::LinearSpring<hpsim::RotationalAxis>, "rotational.spring")
