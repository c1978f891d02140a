#include "framework/core/registry.hpp"

namespace hpsim {

// Continuous integrator; equation in kDescription (hpsim describe signal.integrator).
class Integrator final : public ComponentBase<Integrator> {
 public:
  static constexpr const char* kDescription =
      "Continuous integrator.\n  dy/dt = gain * u,  y(t0) = y0";

  explicit Integrator(Builder& b) {
    gain_ = b.real("gain", "1", 1.0, Bounds::any(), "gain k");
    const double y0 = b.real("y0", "1", 0.0, Bounds::any(), "initial output");
    input_ = b.signal_input("u", "input");
    output_ = b.signal_output("y", "integral");
    state_ = b.differential("state", "1", y0, 1.0, "integral");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.set_residual(state_, x.derivative(state_) - gain_ * x.signal(input_));
    x.set_output(output_, x.value(state_));
  }

 private:
  double gain_ = 1.0;
  PortId input_, output_;
  VarId state_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Integrator, "signal.integrator")
