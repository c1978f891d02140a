#include "components/mechanical/axis.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Force or torque source; equations in kDescription (translational.force, rotational.torque).
template <class Axis>
class EffortSource final : public ComponentBase<EffortSource<Axis>> {
 public:
  static constexpr const char* kDescription =
      Axis::kHasGravity
          ? "Ideal force source: pushes its net with the force given by signal input u [N].\n"
            "  through = -u  (the net receives +u)"
          : "Ideal torque source: drives its net with the torque of signal input u [N*m].\n"
            "  through = -u  (the net receives +u)";

  explicit EffortSource(Builder& b) {
    port_ = b.port("p", Axis::kDomain, "flange the effort acts on");
    input_ = b.signal_input("u", Axis::kEffort);
    b.signal_unit(input_, Axis::kEffortUnit);
    effort_ = b.observable(Axis::kEffort, Axis::kEffortUnit, "applied effort");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.add_through(port_, -x.signal(input_));
    x.observe(effort_, x.signal(input_));
  }

 private:
  PortId port_;
  PortId input_;
  ObservableId effort_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::EffortSource<hpsim::TranslationalAxis>, "translational.force")
HPSIM_REGISTER_COMPONENT(hpsim::EffortSource<hpsim::RotationalAxis>, "rotational.torque")
