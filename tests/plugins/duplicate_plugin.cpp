// A plugin that registers a type hpsim already has.
#include "framework/core/plugin.hpp"
#include "framework/core/registry.hpp"

namespace plugintest {

class FakeOrifice final : public hpsim::ComponentBase<FakeOrifice> {
 public:
  static constexpr const char* kDescription = "Test plugin: clashes with a built-in type.";
  explicit FakeOrifice(hpsim::Builder& b) {
    port_ = b.port("a", hpsim::Domain::kHydraulic, "port");
  }
  template <class S>
  void residual(hpsim::Equations<S>& x) const {
    x.add_through(port_, S(0.0));
  }

 private:
  hpsim::PortId port_;
};

}  // namespace plugintest

HPSIM_REGISTER_COMPONENT(plugintest::FakeOrifice, "hydraulic.orifice")
HPSIM_PLUGIN("duplicate test plugin")
