#include "framework/core/registry.hpp"

namespace hpsim {

// Ideal pressure source; equations in kDescription (hpsim describe hydraulic.pressure_source).
class PressureSource : public ComponentBase<PressureSource> {
 public:
  static constexpr const char* kDescription =
      "Ideal pressure source: imposes the pressure of its net, supplies any flow.\n"
      "  p_a = pressure  (or the signal p_set when connected)\n"
      "  flow: unknown flow delivered into the net";

  explicit PressureSource(Builder& b) : PressureSource(b, std::nullopt, true) {}

  template <class S>
  void residual(Equations<S>& x) const {
    const S target = x.connected(setpoint_) ? S(x.signal(setpoint_)) : S(pressure_);
    x.add_through(port_, -x.value(supplied_));
    x.set_residual(supplied_, x.across(port_) - target);
    x.observe(flow_, x.value(supplied_));
  }

 protected:
  PressureSource(Builder& b, std::optional<double> default_pressure, bool with_setpoint)
      : pressure_(b.real("pressure", "Pa", default_pressure, Bounds::positive(),
                         "imposed pressure (absolute)")),
        port_(b.port("a", Domain::kHydraulic, "fluid connection")),
        setpoint_(with_setpoint ? b.signal_input("p_set", "pressure set-point", true) : PortId{}),
        supplied_(b.algebraic("q", "m^3/s", 0.0, 1e-4, "flow delivered into the net")),
        flow_(b.observable("flow", "m^3/s", "flow delivered into the net")) {
    b.imposes_across(port_);
    if (with_setpoint) b.signal_unit(setpoint_, "Pa");
    b.across_start(port_, pressure_);
  }

 private:
  double pressure_;
  PortId port_;
  PortId setpoint_;
  VarId supplied_;
  ObservableId flow_;
};

// Tank; equations in kDescription (hpsim describe hydraulic.tank).
class Tank final : public PressureSource {
 public:
  static constexpr const char* kDescription =
      "Tank (reservoir) at constant pressure, atmospheric by default.\n"
      "  p_a = pressure;  flow: unknown flow delivered into the net (negative when filling)";

  explicit Tank(Builder& b) : PressureSource(b, kAtmosphericPressure, false) {}
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::PressureSource, "hydraulic.pressure_source")
HPSIM_REGISTER_COMPONENT(hpsim::Tank, "hydraulic.tank")
