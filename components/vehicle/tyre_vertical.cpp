#include "components/vehicle/vertical_contact.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Vertical tyre; equations in kDescription (hpsim describe vehicle.tyre_vertical).
class TyreVertical final : public ContactComponent<TyreVertical> {
 public:
  static constexpr const char* kDescription =
      "Vertical tyre: point-contact spring and damper on a road height signal, with lift-off.\n"
      "  compression d = d0 + z_road - x_hub,  dx_hub/dt = v_hub\n"
      "  damped velocity v = v_hub - z_road' (damping_on relative: F = k d + c d', paper\n"
      "    Eq. 19; z_road' from road_rate, e.g. vehicle.road's dy) or v = v_hub (hub)\n"
      "  in contact: F = k d - c v (F >= 0, pushes the hub up); airborne: F = 0\n"
      "  in contact while min(k d, k d - c v) > 0: lift-off and touch-down are the events\n"
      "  of that one function; d0 is set by the static-equilibrium solve\n"
      "  relative is the Kelvin-Voigt tyre of the paper and the closed-form quarter car; its\n"
      "  c z_road' is an impulse where the road steps at once (give the steps a rise time).\n"
      "  hub damps the hub against the ground instead: finite on ideal steps, but without\n"
      "  c z_road' the linear quarter car's response is 2 % low at 1 Hz, 19 % at 3.5 Hz,\n"
      "  57 % at 10 Hz (c = 6000 N s/m, k = 180 kN/m)\n"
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
