// The vertical contact of a tyre with the road, shared by the tyre components.
//   compression d = d0 + z_road - x_hub,   dx_hub/dt = v_hub
//   damped velocity v = v_hub - z_road' (damping_on: relative, paper Eq. 19: F = k d + c d')
//                   v = v_hub           (damping_on: hub)
//   in contact: F = k d - c v (pushes the hub up, F >= 0);  airborne: F = 0
//   contact holds while g = min(k d, k d - c v) > 0: the tyre is compressed and its spring
//   and damper together still push
// The relative law is the Kelvin-Voigt tyre of the paper and of the closed-form quarter car;
// it needs the road's rate, which is unbounded where the road steps. The hub law damps the
// hub against the ground frame instead: finite on a road of ideal steps, but it leaves out
// the c z_road' the road feeds through the tyre (the response of the linear quarter car of
// models/quarter_car is then 2 % low at 1 Hz, 19 % at 3.5 Hz, 57 % at 10 Hz).
// d0, the static compression, is free at rest (the static-equilibrium solve sets it);
// lift-off (g falls to 0) and touch-down (g rises to 0) are events of the one function g,
// so a tyre that leaves the road while still compressed (its damper pulling it off)
// touches down again as soon as it pushes, and a road that steps away or up under a
// tyre switches it at the step.
#pragma once

#include <algorithm>
#include <span>

#include "framework/core/component.hpp"

namespace hpsim {

class VerticalContact {
 public:
  // Declares the parameters, the hub and road ports, the states and the contact mode.
  explicit VerticalContact(Builder& b) {
    stiffness_ = b.real("stiffness", "N/m", std::nullopt, Bounds::positive(), "radial stiffness k");
    damping_ = b.real("damping", "N*s/m", 0.0, Bounds::non_negative(), "radial damping c");
    const double d0 = b.real("compression0", "m", 0.0, Bounds::any(),
                             "static compression (guess; set by start: equilibrium)");
    const bool relative = b.choice("damping_on", {"relative", "hub"}, "relative",
                                   "velocity the damping acts on: relative (v_hub - z_road', "
                                   "paper Eq. 19) or hub (v_hub)") == "relative";
    hub_ = b.port("hub", Domain::kTranslational, "wheel hub (vertical)");
    road_ = b.signal_input("road", "road height under the tyre");
    // Without damping the relative law has no use for the road's rate either.
    reads_road_rate_ = relative && damping_ > 0.0;
    road_rate_ = b.signal_input("road_rate", "road height rate z_road' (damping_on relative)",
                                !reads_road_rate_);
    if (!reads_road_rate_) b.unread_input(road_rate_);
    b.signal_unit(road_, "m");
    b.signal_unit(road_rate_, "m/s");
    hub_position_ = b.differential("x_hub", "m", 0.0, 0.01, "hub position");
    static_compression_ = b.differential("d0", "m", d0, 0.01, "static compression");
    b.free_at_rest(static_compression_);
    contact_ = b.mode("contact", 1.0, "1 while the tyre touches the road");
    start_load_ = b.mode("start_load", 0.0, "tyre load at the start (after any settling)");
    b.zero_crossing("contact");
  }

  // The observable "force" (the tyre load) and its physical range: a tyre cannot pull its
  // wheel down, so a negative load means a lift-off was missed. The tolerance, the load of
  // 1 um of compression, is far above what locating the lift-off event leaves.
  ObservableId declare_load(Builder& b) const {
    const ObservableId load = b.observable("force", "N", "tyre load (vertical force on the hub)");
    b.range(load, Bounds::non_negative(), stiffness_ * 1e-6,
            "a tyre cannot pull its wheel down: a negative load is a missed lift-off");
    return load;
  }

  template <class S>
  S compression(const Equations<S>& x) const {
    return x.value(static_compression_) + x.signal(road_) - x.value(hub_position_);
  }

  // The vertical load; stamps it on the hub and writes the contact's state equations.
  template <class S>
  S apply(Equations<S>& x) const {
    const S load = x.mode(contact_) > 0.5
                       ? stiffness_ * compression(x) - damping_ * damped_velocity(x)
                       : S(0.0);
    x.add_through(hub_, -load);
    x.set_residual(hub_position_, x.derivative(hub_position_) - x.across(hub_));
    x.set_residual(static_compression_, x.derivative(static_compression_));
    return load;
  }

  // The load minus its value at the start: the dynamic tyre load.
  template <class S>
  S load_change(const Equations<S>& x, const S& load) const {
    return load - x.mode(start_load_);
  }

  // A tyre that starts above the road starts airborne.
  void initialize_modes(const LocalState& x, Modes& modes) const {
    const double load = stiffness_ * compression(x) - damping_ * damped_velocity(x);
    const bool in_contact = contact_function(x) > 0.0;
    modes.set(contact_, in_contact ? 1.0 : 0.0);
    modes.set(start_load_, in_contact ? load : 0.0);
  }

  // Energy stored in the tyre's spring: k d^2 / 2 while in contact.
  template <class S>
  S energy(const Equations<S>& x) const {
    const S d = compression(x);
    return x.mode(contact_) > 0.5 ? 0.5 * stiffness_ * d * d : S(0.0);
  }

  // In contact: -g (rises when the tyre stops pushing); airborne: g (rises when it pushes).
  void zero_crossings(const LocalState& x, std::span<double> g) const {
    g[0] = x.mode(contact_) > 0.5 ? -contact_function(x) : contact_function(x);
  }

  void on_zero_crossing(int direction, const LocalState& x, Modes& modes) const {
    if (direction > 0) modes.set(contact_, x.mode(contact_) > 0.5 ? 0.0 : 1.0);
  }

 private:
  // The velocity the damper acts on: v_hub - z_road' or v_hub.
  template <class S>
  S damped_velocity(const Equations<S>& x) const {
    return reads_road_rate_ ? x.across(hub_) - x.signal(road_rate_) : x.across(hub_);
  }

  // min(k d, k d - c v): positive exactly when the tyre is compressed and pushes.
  double contact_function(const LocalState& x) const {
    const double spring = stiffness_ * compression(x);
    return std::min(spring, spring - damping_ * damped_velocity(x));
  }

  double stiffness_ = 0.0, damping_ = 0.0;
  bool reads_road_rate_ = false;  // damping_on relative, with damping: v = v_hub - z_road'
  PortId hub_, road_, road_rate_;
  VarId hub_position_, static_compression_;
  ModeId contact_, start_load_;
};

// A component resting on the road through a VerticalContact: owns it and hands it the
// lift-off and touch-down events.
template <class Derived>
class ContactComponent : public ComponentBase<Derived> {
 public:
  void zero_crossings(const LocalState& x, std::span<double> g) const override {
    contact_.zero_crossings(x, g);
  }
  void on_zero_crossing(int, int direction, const LocalState& x, Modes& modes) const override {
    contact_.on_zero_crossing(direction, x, modes);
  }
  void initialize_modes(const LocalState& x, Modes& modes) const override {
    contact_.initialize_modes(x, modes);
  }

 protected:
  explicit ContactComponent(Builder& b) : contact_(b) {}
  VerticalContact contact_;
};

}  // namespace hpsim
