#include "framework/core/registry.hpp"

namespace hpsim {

// Relay with hysteresis; equations in kDescription (hpsim describe signal.relay).
class Relay final : public ComponentBase<Relay> {
 public:
  static constexpr const char* kDescription =
      "Relay with hysteresis (a real mode switch: located by root finding).\n"
      "  off -> on when u rises through on_threshold; on -> off when u falls through "
      "off_threshold\n"
      "  y = on_value when on, off_value when off";

  explicit Relay(Builder& b) {
    on_threshold_ = b.real("on_threshold", "1", std::nullopt, Bounds::any(), "switch-on level");
    off_threshold_ = b.real("off_threshold", "1", std::nullopt, Bounds::any(), "switch-off level");
    b.require(off_threshold_ < on_threshold_, "off_threshold",
              "off_threshold must be below on_threshold (hysteresis band)");
    on_value_ = b.real("on_value", "1", 1.0, Bounds::any(), "output when on");
    off_value_ = b.real("off_value", "1", 0.0, Bounds::any(), "output when off");
    const bool initially_on = b.boolean("initially_on", false, "state at t0");
    input_ = b.signal_input("u", "input");
    output_ = b.signal_output("y", "output");
    on_ = b.mode("on", initially_on ? 1.0 : 0.0, "1 when on");
    b.zero_crossing("switch");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(output_, S(x.mode(on_) > 0.5 ? on_value_ : off_value_));
  }

  // Off: u - on_threshold (rises through 0). On: off_threshold - u (rises through 0).
  void zero_crossings(const LocalState& x, std::span<double> g) const override {
    const double u = x.signal(input_);
    g[0] = x.mode(on_) > 0.5 ? off_threshold_ - u : u - on_threshold_;
  }

  void on_zero_crossing(int /*index*/, int direction, const LocalState& x,
                        Modes& modes) const override {
    if (direction > 0) modes.set(on_, x.mode(on_) > 0.5 ? 0.0 : 1.0);
  }

 private:
  double on_threshold_ = 0.0, off_threshold_ = 0.0, on_value_ = 1.0, off_value_ = 0.0;
  PortId input_, output_;
  ModeId on_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Relay, "signal.relay")
