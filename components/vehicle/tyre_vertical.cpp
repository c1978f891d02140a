#include "components/vehicle/vertical_contact.hpp"
#include "framework/registry.hpp"

namespace hpsim {

// Vertical tyre: a point-contact spring and damper between the road height (a signal)
// and the hub, that can lift off (see VerticalContact).
// The damping acts on the hub velocity only: paper Eq. 19 applies c to (z_r' - z_us'),
// which is a train of impulses on the random-step road.
class TyreVertical final : public ContactComponent<TyreVertical> {
 public:
  static constexpr const char* kDescription =
      "Vertical tyre: point-contact spring and damper on a road height signal, with lift-off.\n"
      "  compression d = d0 + z_road - x_hub,  dx_hub/dt = v_hub\n"
      "  in contact: F = k d - c v_hub (F >= 0, pushes the hub up); airborne: F = 0\n"
      "  damping on the hub velocity only (the road may step); d0 is set by the static-\n"
      "  equilibrium solve; in contact while min(k d, k d - c v_hub) > 0: lift-off and\n"
      "  touch-down are the events of that one function\n"
      "  load_change = F - F(t0): the dynamic tyre load";

  explicit TyreVertical(Builder& b) : ContactComponent(b) {
    force_ = contact_.declare_load(b);
    load_change_ = b.observable("load_change", "N", "tyre load minus the static load");
    energy_ = b.observable("energy", "J", "energy in the tyre's radial spring");
    compression_ = b.observable("compression", "m", "tyre compression");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S load = contact_.apply(x);
    x.observe(force_, load);
    x.observe(load_change_, contact_.load_change(x, load));
    x.observe(energy_, contact_.energy(x));
    x.observe(compression_, contact_.compression(x));
  }

 private:
  ObservableId force_, load_change_, compression_, energy_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::TyreVertical, "vehicle.tyre_vertical")
