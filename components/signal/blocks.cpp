#include <fmt/format.h>

#include <algorithm>

#include "framework/core/registry.hpp"

namespace hpsim {

// Gain; equation in kDescription (hpsim describe signal.gain).
class Gain final : public ComponentBase<Gain> {
 public:
  static constexpr const char* kDescription = "Gain: scales its input.\n  y = gain * u";

  explicit Gain(Builder& b) {
    gain_ = b.real("gain", "1", std::nullopt, Bounds::any(), "gain k");
    input_ = b.signal_input("u", "input");
    output_ = b.signal_output("y", "k u");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(output_, gain_ * x.signal(input_));
  }

 private:
  double gain_ = 1.0;
  PortId input_, output_;
};

// Weighted sum; equation in kDescription (hpsim describe signal.sum).
class Sum final : public ComponentBase<Sum> {
 public:
  static constexpr const char* kDescription =
      "Weighted sum of inputs u1 ... un (n = length of weights).\n  y = sum_i weights[i] * u_i";

  explicit Sum(Builder& b) {
    weights_ = b.real_list("weights", "1", std::vector<double>{1.0, -1.0}, Bounds::any(),
                           "one weight per input, e.g. [1, -1] for u1 - u2");
    b.require(!weights_.empty(), "weights", "needs at least one weight");
    for (std::size_t i = 0; i < weights_.size(); ++i)
      inputs_.push_back(b.signal_input(fmt::format("u{}", i + 1), fmt::format("input {}", i + 1)));
    output_ = b.signal_output("y", "weighted sum");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    S total = S(0.0);
    for (std::size_t i = 0; i < inputs_.size(); ++i) total += weights_[i] * x.signal(inputs_[i]);
    x.set_output(output_, total);
  }

 private:
  std::vector<double> weights_;
  std::vector<PortId> inputs_;
  PortId output_;
};

// Saturation; equation in kDescription (hpsim describe signal.saturation).
class Saturation final : public ComponentBase<Saturation> {
 public:
  static constexpr const char* kDescription =
      "Saturation.\n"
      "  y = min(max(u, lower), upper)\n"
      "Piecewise linear: a continuous loop through it has a corner in its Jacobian where u\n"
      "crosses a limit; in a sampled controller it acts only at the hits.";

  explicit Saturation(Builder& b) {
    lower_ = b.real("lower", "1", std::nullopt, Bounds::any(), "lower limit");
    upper_ = b.real("upper", "1", std::nullopt, Bounds::any(), "upper limit");
    b.require(lower_ < upper_, "upper", "must be above 'lower'");
    input_ = b.signal_input("u", "input");
    output_ = b.signal_output("y", "limited input");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& u = x.signal(input_);
    if (value_of(u) < lower_) {
      x.set_output(output_, S(lower_));
    } else if (value_of(u) > upper_) {
      x.set_output(output_, S(upper_));
    } else {
      x.set_output(output_, u);
    }
  }

 private:
  double lower_ = -1.0, upper_ = 1.0;
  PortId input_, output_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Gain, "signal.gain")
HPSIM_REGISTER_COMPONENT(hpsim::Sum, "signal.sum")
HPSIM_REGISTER_COMPONENT(hpsim::Saturation, "signal.saturation")
