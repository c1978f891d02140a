#include <memory>

#include "components/common/waveform.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

namespace {

// A source's `unit`: what its values are in, and so what its output carries. Without one the
// values are plain numbers and the signal has no unit (it feeds any input unchecked).
std::string source_unit(Builder& b) {
  return b.unit_name("unit",
                     "unit of the values and of y (m, mm, bar, N*m, ...), a plain number read in "
                     "it; none: plain numbers, and y feeds any input");
}

// Declares the output `y` in `unit`.
PortId source_output(Builder& b, const std::string& unit) {
  const PortId output = b.signal_output("y", "output");
  b.signal_unit(output, unit);
  return output;
}

}  // namespace

// Constant signal; equation in kDescription (hpsim describe signal.constant).
class ConstantSignal final : public ComponentBase<ConstantSignal> {
 public:
  static constexpr const char* kDescription = "Constant signal.\n  y = value";

  explicit ConstantSignal(Builder& b) {
    const std::string unit = source_unit(b);
    value_ =
        b.real("value", unit.empty() ? "1" : unit, std::nullopt, Bounds::any(), "output value");
    output_ = source_output(b, unit);
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(output_, S(value_));
  }

 private:
  double value_ = 0.0;
  PortId output_;
};

// A signal that follows a waveform of time; the subclasses fix its kind.
class WaveformSignal : public ComponentBase<WaveformSignal> {
 public:
  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(output_, S(waveform_->value(x.time())));
  }
  double next_time_event(double t) const override { return waveform_->next_discontinuity(t); }

 protected:
  WaveformSignal(Builder& b, Waveform::Kind kind) {
    const std::string unit = source_unit(b);
    waveform_ = std::make_unique<Waveform>(b, kind, unit.empty() ? "1" : unit, false);
    output_ = source_output(b, unit);
  }

 private:
  std::unique_ptr<Waveform> waveform_;
  PortId output_;
};

class SineSignal final : public WaveformSignal {
 public:
  static constexpr const char* kDescription =
      "Sine signal.\n  y = offset + amplitude sin(2 pi frequency t + phase)";
  explicit SineSignal(Builder& b) : WaveformSignal(b, Waveform::Kind::kSine) {}
};

class StepSignal final : public WaveformSignal {
 public:
  static constexpr const char* kDescription =
      "Step signal; the solver restarts at the step.\n"
      "  y = initial for t < time, initial + height after";
  explicit StepSignal(Builder& b) : WaveformSignal(b, Waveform::Kind::kStep) {}
};

class TableSignal final : public WaveformSignal {
 public:
  static constexpr const char* kDescription =
      "Piecewise-linear signal through (times, values), held constant outside them.\n"
      "  the solver restarts at each breakpoint";
  explicit TableSignal(Builder& b) : WaveformSignal(b, Waveform::Kind::kTable) {}
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::ConstantSignal, "signal.constant")
HPSIM_REGISTER_COMPONENT(hpsim::SineSignal, "signal.sine")
HPSIM_REGISTER_COMPONENT(hpsim::StepSignal, "signal.step")
HPSIM_REGISTER_COMPONENT(hpsim::TableSignal, "signal.table")
