#include <numbers>

#include "framework/core/registry.hpp"

namespace hpsim {

// First-order low-pass filter; equation in kDescription (hpsim describe signal.low_pass).
class LowPass final : public ComponentBase<LowPass> {
 public:
  static constexpr const char* kDescription =
      "First-order low-pass filter.\n"
      "  T dy/dt + y = gain * u,  T = 1 / (2 pi cutoff),  y(t0) = y0";

  explicit LowPass(Builder& b) {
    const double cutoff =
        b.real("cutoff", "Hz", std::nullopt, Bounds::positive(), "corner frequency f_c (-3 dB)");
    time_constant_ = 1.0 / (2.0 * std::numbers::pi * cutoff);
    gain_ = b.real("gain", "1", 1.0, Bounds::any(), "static gain k");
    const double y0 = b.real("y0", "1", 0.0, Bounds::any(), "initial output");
    input_ = b.signal_input("u", "input");
    output_ = b.signal_output("y", "filtered input");
    state_ = b.differential("state", "1", y0, 1.0, "filter output");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& y = x.value(state_);
    x.set_residual(state_, time_constant_ * x.derivative(state_) + y - gain_ * x.signal(input_));
    x.set_output(output_, y);
  }

 private:
  double time_constant_ = 1.0, gain_ = 1.0;
  PortId input_, output_;
  VarId state_;
};

// Second-order filter; equation in kDescription (hpsim describe signal.second_order).
class SecondOrder final : public ComponentBase<SecondOrder> {
 public:
  static constexpr const char* kDescription =
      "Second-order filter: a low-pass, or the dynamics of a sensor or actuator.\n"
      "  y'' + 2 zeta w_n y' + w_n^2 y = gain w_n^2 u,  w_n = 2 pi frequency; starts at rest";

  explicit SecondOrder(Builder& b) {
    const double frequency =
        b.real("frequency", "Hz", std::nullopt, Bounds::positive(), "natural frequency f_n");
    natural_ = 2.0 * std::numbers::pi * frequency;
    damping_ = b.real("damping", "1", 0.7071, Bounds::positive(), "damping ratio zeta");
    gain_ = b.real("gain", "1", 1.0, Bounds::any(), "static gain k");
    input_ = b.signal_input("u", "input");
    output_ = b.signal_output("y", "filtered input");
    value_ = b.differential("value", "1", 0.0, 1.0, "filter output y");
    rate_ = b.differential("rate", "1/s", 0.0, natural_, "dy/dt");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& y = x.value(value_);
    const S& rate = x.value(rate_);
    x.set_residual(value_, x.derivative(value_) - rate);
    x.set_residual(rate_, x.derivative(rate_) + 2.0 * damping_ * natural_ * rate +
                              natural_ * natural_ * (y - gain_ * x.signal(input_)));
    x.set_output(output_, y);
  }

 private:
  double natural_ = 1.0, damping_ = 0.7071, gain_ = 1.0;
  PortId input_, output_;
  VarId value_, rate_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::LowPass, "signal.low_pass")
HPSIM_REGISTER_COMPONENT(hpsim::SecondOrder, "signal.second_order")
