#include <algorithm>
#include <cmath>

#include "framework/core/registry.hpp"

namespace hpsim {

// Discrete PID controller; equations in kDescription (hpsim describe control.pid).
class Pid final : public ComponentBase<Pid> {
 public:
  static constexpr const char* kDescription =
      "Discrete PID controller (paper Eqs. 58-59), trapezoidal integral, derivative on the\n"
      "measurement, output limits with conditional-integration anti-windup.\n"
      "  u(k) = Kp e(k) + u_i(k) - Kp Td/dT (PV(k) - PV(k-1)),\n"
      "  u_i(k) = u_i(k-1) + Kp/Ti (e(k) + e(k-1))/2 dT,  e = SP - PV\n"
      "  u is limited to [u_min, u_max]; while it is limited, u_i does not move further into\n"
      "  the limit. At the first hit e(k-1) = e(k) and PV(k-1) = PV(k): no derivative kick.";

  explicit Pid(Builder& b) {
    period_ = b.sampled("sample period dT");
    kp_ = b.real("kp", "1", std::nullopt, Bounds::any(), "proportional gain Kp");
    ti_ = b.real("ti", "s", kInfinity, Bounds::positive(), "integral time Ti (inf: no integral)");
    td_ = b.real("td", "s", 0.0, Bounds::non_negative(), "derivative time Td");
    u_min_ = b.real("u_min", "1", -kInfinity, Bounds::any(), "lower output limit");
    u_max_ = b.real("u_max", "1", kInfinity, Bounds::any(), "upper output limit");
    b.require(u_min_ < u_max_, "u_max", "must be above 'u_min'");
    setpoint_value_ =
        b.real("setpoint", "1", 0.0, Bounds::any(), "set-point when input 'sp' is unconnected");
    measurement_ = b.signal_input("pv", "process value PV");
    setpoint_ = b.signal_input("sp", "set-point SP (optional)", true);
    output_ = b.signal_output("u", "controller output, held between hits");
    held_ = b.mode("output", 0.0, "output u(k)");
    integral_ = b.mode("integral", 0.0, "integral part u_i(k)");
    last_error_ = b.mode("last_error", 0.0, "e(k-1)");
    last_measurement_ = b.mode("last_measurement", 0.0, "PV(k-1)");
    started_ = b.mode("started", 0.0, "1 after the first hit");
    integral_observable_ = b.observable("integral", "1", "integral part u_i");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(output_, S(x.mode(held_)));
    x.observe(integral_observable_, S(x.mode(integral_)));
  }

  void on_sample(const LocalState& x, Modes& modes) const override {
    const double measured = x.signal(measurement_);
    const double target = x.connected(setpoint_) ? x.signal(setpoint_) : setpoint_value_;
    const double error = target - measured;
    const bool first = modes[started_] == 0.0;
    const double last_error = first ? error : modes[last_error_];
    const double last_measured = first ? measured : modes[last_measurement_];
    const double increment =
        std::isfinite(ti_) ? kp_ / ti_ * 0.5 * (error + last_error) * period_ : 0.0;
    const double derivative = -kp_ * td_ / period_ * (measured - last_measured);
    double integral = modes[integral_] + increment;
    double demand = kp_ * error + integral + derivative;
    const double limited = std::clamp(demand, u_min_, u_max_);
    if (limited != demand && (demand - limited) * increment > 0.0) {
      integral = modes[integral_];
      demand = kp_ * error + integral + derivative;
    }
    modes.set(held_, std::clamp(demand, u_min_, u_max_));
    modes.set(integral_, integral);
    modes.set(last_error_, error);
    modes.set(last_measurement_, measured);
    modes.set(started_, 1.0);
  }

 private:
  double period_ = 0.01, kp_ = 0.0, ti_ = kInfinity, td_ = 0.0;
  double u_min_ = -kInfinity, u_max_ = kInfinity, setpoint_value_ = 0.0;
  PortId measurement_, setpoint_, output_;
  ModeId held_, integral_, last_error_, last_measurement_, started_;
  ObservableId integral_observable_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Pid, "control.pid")
