#include "framework/core/registry.hpp"

namespace hpsim {

// Zero-order hold; equation in kDescription (hpsim describe signal.sample_hold).
class SampleHold final : public ComponentBase<SampleHold> {
 public:
  static constexpr const char* kDescription =
      "Zero-order hold: samples u every period (the solver stops at each hit).\n"
      "  y(t) = u(t_k)  for t_k <= t < t_k+1,  t_k = offset + k period";

  explicit SampleHold(Builder& b) {
    b.sampled();
    input_ = b.signal_input("u", "input");
    output_ = b.signal_output("y", "held value");
    held_ =
        b.mode("held", b.real("initial", "1", 0.0, Bounds::any(), "output before the first sample"),
               "held value");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(output_, S(x.mode(held_)));
  }

  void on_sample(const LocalState& x, Modes& modes) const override {
    modes.set(held_, x.signal(input_));
  }

 private:
  PortId input_, output_;
  ModeId held_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::SampleHold, "signal.sample_hold")
