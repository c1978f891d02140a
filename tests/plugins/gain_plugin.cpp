// A well-formed plugin: one signal gain, registered the built-in way.
#include "framework/core/plugin.hpp"
#include "framework/core/registry.hpp"

namespace plugintest {

// y = k u
class Gain final : public hpsim::ComponentBase<Gain> {
 public:
  static constexpr const char* kDescription = "Test plugin: signal gain.\n  y = gain * u";
  explicit Gain(hpsim::Builder& b) {
    gain_ = b.real("gain", "1", std::nullopt, hpsim::Bounds::any(), "gain");
    input_ = b.signal_input("u", "input");
    output_ = b.signal_output("y", "output");
  }
  template <class S>
  void residual(hpsim::Equations<S>& x) const {
    x.set_output(output_, gain_ * x.signal(input_));
  }

 private:
  double gain_ = 0.0;
  hpsim::PortId input_, output_;
};

}  // namespace plugintest

HPSIM_REGISTER_COMPONENT(plugintest::Gain, "plugintest.gain")
HPSIM_PLUGIN("gain test plugin")
