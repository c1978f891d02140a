// A plugin whose component throws from its own code after a set time, for the tests of
// what hpsim does with exceptions from component code (located errors, one failed case).
#include <new>
#include <stdexcept>

#include "framework/core/plugin.hpp"
#include "framework/core/registry.hpp"

namespace plugintest {

// A liquid volume, q = (V / B) dp/dt at port a, whose residual or sample handler throws
// from t >= at: an int, a std::runtime_error or std::bad_alloc.
class Throwing final : public hpsim::ComponentBase<Throwing> {
 public:
  static constexpr const char* kDescription =
      "Test plugin: a volume whose residual or sample handler throws from t >= at.\n"
      "  q = (V / B) dp/dt";
  explicit Throwing(hpsim::Builder& b) {
    what_ = b.choice("throw", {"int", "runtime_error", "bad_alloc"}, "int", "what it throws");
    in_sample_ =
        b.choice("where", {"residual", "sample"}, "residual", "where it throws") == "sample";
    at_ = b.real("at", "s", 0.1, hpsim::Bounds::non_negative(), "when it starts throwing");
    port_ = b.port("a", hpsim::Domain::kHydraulic, "fluid connection");
    b.uses_across_derivative(port_);
    b.across_start(port_, 1e5);
    if (in_sample_) b.sample_period(0.01);
  }
  template <class S>
  void residual(hpsim::Equations<S>& x) const {
    if (!in_sample_ && x.time() >= at_) raise();
    x.add_through(port_, 1e-12 * x.across_derivative(port_));
  }
  void on_sample(const hpsim::LocalState& x, hpsim::Modes&) const override {
    if (x.time() >= at_) raise();
  }

 private:
  void raise() const {
    if (what_ == "int") throw 42;
    if (what_ == "bad_alloc") throw std::bad_alloc();
    throw std::runtime_error("the plugin's table has no entry for this state");
  }

  std::string what_;
  bool in_sample_ = false;
  double at_ = 0.0;
  hpsim::PortId port_;
};

}  // namespace plugintest

HPSIM_REGISTER_COMPONENT(plugintest::Throwing, "plugintest.throwing")
HPSIM_PLUGIN("throwing test plugin")
