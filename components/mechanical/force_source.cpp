#include "framework/registry.hpp"

namespace hpsim {

// Applies the force of its signal input to its net, in the + direction.
//   f = -u      (the net feels +u)
class ForceSource final : public ComponentBase<ForceSource> {
 public:
  static constexpr const char* kDescription =
      "Ideal force source: pushes its net with the force given by signal input u [N].\n"
      "  through = -u  (the net receives +u)";

  explicit ForceSource(Builder& b) {
    port_ = b.port("p", Domain::kTranslational, "flange the force acts on");
    input_ = b.signal_input("u", "force [N]");
    force_ = b.observable("force", "N", "applied force");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.add_through(port_, -x.signal(input_));
    x.observe(force_, x.signal(input_));
  }

 private:
  PortId port_;
  PortId input_;
  ObservableId force_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::ForceSource, "translational.force")
