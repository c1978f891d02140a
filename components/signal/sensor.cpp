#include "framework/core/registry.hpp"

namespace hpsim {

// Sampled sensor; equation in kDescription (hpsim describe signal.sensor).
class Sensor final : public ComponentBase<Sensor> {
 public:
  static constexpr const char* kDescription =
      "Sampled sensor of any observable, port or variable of another component ('of: body.az').\n"
      "  y(t) = gain * q(t_k) + bias  for t_k <= t < t_k+1,  t_k = offset + k period";

  explicit Sensor(Builder& b) {
    b.sampled();
    measured_ = b.observed_input(
        "of",
        "what is measured: 'component.observable' (or a port or variable; a path into a "
        "subsystem, or a subsystem's named output)");
    gain_ = b.real("gain", "1", 1.0, Bounds::any(), "gain (SI value of the measured quantity)");
    bias_ = b.real("bias", "1", 0.0, Bounds::any(), "added to the output");
    output_ = b.signal_output("y", "measurement");
    held_ = b.mode("held",
                   b.real("initial", "1", 0.0, Bounds::any(),
                          "output before the first "
                          "sample"),
                   "held measurement");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(output_, S(x.mode(held_)));
  }

  void on_sample(const LocalState& x, Modes& modes) const override {
    modes.set(held_, gain_ * x.observed_input(measured_) + bias_);
  }

 private:
  double gain_ = 1.0, bias_ = 0.0;
  ObservedInputId measured_;
  PortId output_;
  ModeId held_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Sensor, "signal.sensor")
