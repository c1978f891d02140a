#include "components/mechanical/axis.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Fixed point or shaft; equations in kDescription (translational.ground, rotational.fixed).
template <class Axis>
class Fixed final : public ComponentBase<Fixed<Axis>> {
 public:
  static constexpr const char* kDescription =
      Axis::kHasGravity ? "Fixed point: imposes v = 0 on its net.\n"
                          "  v_p = 0;  force: unknown reaction from the net on the ground"
                        : "Fixed shaft: imposes w = 0 on its net.\n"
                          "  w_p = 0;  torque: unknown reaction from the net on the support";

  explicit Fixed(Builder& b) {
    port_ = b.port("p", Axis::kDomain, "flange");
    b.imposes_across(port_);
    reaction_ = b.algebraic("f", Axis::kEffortUnit, 0.0, Axis::kEffortNominal,
                            "reaction from the net on the support");
    effort_ =
        b.observable(Axis::kEffort, Axis::kEffortUnit, "reaction from the net on the support");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.add_through(port_, x.value(reaction_));
    x.set_residual(reaction_, x.across(port_));
    x.observe(effort_, x.value(reaction_));
  }

 private:
  PortId port_;
  VarId reaction_;
  ObservableId effort_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Fixed<hpsim::TranslationalAxis>, "translational.ground")
HPSIM_REGISTER_COMPONENT(hpsim::Fixed<hpsim::RotationalAxis>, "rotational.fixed")
