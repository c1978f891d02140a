#include "framework/registry.hpp"

namespace hpsim {

// A fixed point: imposes zero velocity and takes whatever reaction force that needs.
//   v_p = 0;   f: unknown reaction
class Ground final : public ComponentBase<Ground> {
 public:
  static constexpr const char* kDescription =
      "Fixed point: imposes v = 0 on its net.\n"
      "  v_p = 0;  force: unknown reaction from the net on the ground";

  explicit Ground(Builder& b) {
    port_ = b.port("p", Domain::kTranslational, "flange");
    b.imposes_across(port_);
    reaction_ = b.algebraic("f", "N", 0.0, 1e3, "force from the net on the ground");
    force_ = b.observable("force", "N", "force from the net on the ground");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.add_through(port_, x.value(reaction_));
    x.set_residual(reaction_, x.across(port_));
    x.observe(force_, x.value(reaction_));
  }

 private:
  PortId port_;
  VarId reaction_;
  ObservableId force_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Ground, "translational.ground")
