#include "framework/core/registry.hpp"

namespace hpsim {

// Ideal flow source; equations in kDescription (hpsim describe hydraulic.flow_source).
class FlowSource final : public ComponentBase<FlowSource> {
 public:
  static constexpr const char* kDescription =
      "Ideal flow source / pump at constant speed: delivers flow into its net at any pressure.\n"
      "  q = flow  (or the signal q_set when connected), e.g. 12 L/min";

  explicit FlowSource(Builder& b) {
    flow_ = b.real("flow", "m^3/s", std::nullopt, Bounds::any(), "delivered flow");
    port_ = b.port("a", Domain::kHydraulic, "delivery port");
    setpoint_ = b.signal_input("q_set", "flow set-point", true);
    b.signal_unit(setpoint_, "m^3/s");
    delivered_ = b.observable("flow", "m^3/s", "delivered flow");
    pressure_ = b.observable("p", "Pa", "delivery pressure");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S q = x.connected(setpoint_) ? S(x.signal(setpoint_)) : S(flow_);
    x.add_through(port_, -q);
    x.observe(delivered_, q);
    x.observe(pressure_, x.across(port_));
  }

 private:
  double flow_ = 0.0;
  PortId port_, setpoint_;
  ObservableId delivered_, pressure_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::FlowSource, "hydraulic.flow_source")
