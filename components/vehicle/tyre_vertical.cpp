#include "framework/registry.hpp"

namespace hpsim {

// Vertical tyre: a point-contact spring and damper between the road height (a signal)
// and the hub, that can lift off.
//   compression  d = d0 + z_road - x_hub,   dx_hub/dt = v_hub
//   contact:     F = k d - c v_hub          (pushes the hub up; F >= 0)
//   airborne:    F = 0
// The damping acts on the hub velocity only: paper Eq. 19 applies c to (z_r' - z_us'),
// which is a train of impulses on the random-step road. d0, the static compression,
// is free at rest: the static-equilibrium solve sets it. Lift-off and touch-down are
// events.
class TyreVertical final : public ComponentBase<TyreVertical> {
 public:
  static constexpr const char* kDescription =
      "Vertical tyre: point-contact spring and damper on a road height signal, with lift-off.\n"
      "  compression d = d0 + z_road - x_hub,  dx_hub/dt = v_hub\n"
      "  in contact: F = k d - c v_hub (F >= 0, pushes the hub up); airborne: F = 0\n"
      "  damping on the hub velocity only (the road may step); d0 is set by the static-\n"
      "  equilibrium solve; lift-off (F falls to 0) and touch-down (d rises to 0) are events\n"
      "  load_change = F - k d0: the dynamic tyre load";

  explicit TyreVertical(Builder& b) {
    stiffness_ = b.real("stiffness", "N/m", std::nullopt, Bounds::positive(), "radial stiffness k");
    damping_ = b.real("damping", "N*s/m", 0.0, Bounds::non_negative(), "radial damping c");
    const double d0 = b.real("compression0", "m", 0.0, Bounds::any(),
                             "static compression (guess; set by start: equilibrium)");
    hub_ = b.port("hub", Domain::kTranslational, "wheel hub");
    road_ = b.signal_input("road", "road height under the tyre [m]");
    hub_position_ = b.differential("x_hub", "m", 0.0, 0.01, "hub position");
    static_compression_ = b.differential("d0", "m", d0, 0.01, "static compression");
    b.free_at_rest(static_compression_);
    contact_ = b.mode("contact", 1.0, "1 while the tyre touches the road");
    b.zero_crossing("contact");
    force_ = b.observable("force", "N", "tyre load (vertical force on the hub)");
    load_change_ = b.observable("load_change", "N", "tyre load minus the static load");
    compression_ = b.observable("compression", "m", "tyre compression");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& d0 = x.value(static_compression_);
    const S compression = d0 + x.signal(road_) - x.value(hub_position_);
    const S force = x.mode(contact_) > 0.5 ? stiffness_ * compression - damping_ * x.across(hub_)
                                           : S(0.0);
    x.add_through(hub_, -force);
    x.set_residual(hub_position_, x.derivative(hub_position_) - x.across(hub_));
    x.set_residual(static_compression_, x.derivative(static_compression_));
    x.observe(force_, force);
    x.observe(load_change_, force - stiffness_ * d0);
    x.observe(compression_, compression);
  }

  // In contact: the force, falling through 0 at lift-off. Airborne: the compression,
  // rising through 0 at touch-down.
  void zero_crossings(const LocalState& x, std::span<double> g) const override {
    const double compression =
        x.value(static_compression_) + x.signal(road_) - x.value(hub_position_);
    g[0] = x.mode(contact_) > 0.5 ? stiffness_ * compression - damping_ * x.across(hub_)
                                  : compression;
  }
  void on_zero_crossing(int, int direction, const LocalState& x, Modes& modes) const override {
    const bool in_contact = x.mode(contact_) > 0.5;
    if (in_contact && direction < 0) modes.set(contact_, 0.0);
    if (!in_contact && direction > 0) modes.set(contact_, 1.0);
  }

 private:
  double stiffness_ = 0.0, damping_ = 0.0;
  PortId hub_, road_;
  VarId hub_position_, static_compression_;
  ModeId contact_;
  ObservableId force_, load_change_, compression_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::TyreVertical, "vehicle.tyre_vertical")
