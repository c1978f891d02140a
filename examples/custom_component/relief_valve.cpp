// A direct-acting pressure-relief valve: a poppet on a spring, pushed open by the inlet
// pressure, with its own dynamics. Written against the installed hpsim, loaded as a
// plugin.
#include <numbers>

#include "components/common/smooth.hpp"
#include "components/hydraulic/fluid_properties.hpp"
#include "components/hydraulic/turbulent_flow.hpp"
#include "framework/core/plugin.hpp"
#include "framework/core/registry.hpp"

namespace relief {

using namespace hpsim;

// Poppet of mass m on a spring k preloaded to open at p_crack, viscous damping c:
//   m dv/dt = (p_in - p_out) A_seat - k x - F0 - c v + F_seat(x) - F_stop(x)
//   dx/dt = v,  F0 = p_crack A_seat
//   q = (rho/rho0) Cd (pi d_seat x+) sqrt(2/rho) dp / (dp^2 + dp_t^2)^(1/4)
// The seat (x = 0) and the stroke end (x = x_max) are stiff contacts that only push.
class ReliefValve final : public ComponentBase<ReliefValve> {
 public:
  static constexpr const char* kDescription =
      "Direct-acting pressure-relief valve with poppet dynamics (plugin example).\n"
      "  m dv/dt = (p_in - p_out) A_seat - k x - p_crack A_seat - c v + contacts\n"
      "  dx/dt = v;  opening area pi d_seat x, flow by the turbulent law with laminar core\n"
      "  contacts: the seat at x = 0 and the stop at x = x_max push back stiffly";

  explicit ReliefValve(Builder& b) : fluid_(b) {
    const double seat =
        b.real("seat_diameter", "m", std::nullopt, Bounds::positive(), "seat diameter");
    seat_area_ = std::numbers::pi / 4.0 * seat * seat;
    seat_perimeter_ = std::numbers::pi * seat;
    const double cracking = b.real("cracking_pressure", "Pa", std::nullopt, Bounds::positive(),
                                   "pressure difference at which the poppet lifts");
    preload_ = cracking * seat_area_;
    stiffness_ = b.real("spring_stiffness", "N/m", std::nullopt, Bounds::positive(), "spring rate");
    mass_ = b.real("poppet_mass", "kg", 0.02, Bounds::positive(), "poppet and spring mass");
    damping_ = b.real("damping", "N*s/m", 50.0, Bounds::non_negative(), "viscous damping");
    max_lift_ = b.real("max_lift", "m", 3e-3, Bounds::positive(), "stroke to the stop");
    discharge_ = b.real("cd", "1", 0.7, Bounds::open_closed(0.0, 1.0), "discharge coefficient");
    inlet_ = b.port("inlet", Domain::kHydraulic, "pressure side");
    outlet_ = b.port("outlet", Domain::kHydraulic, "tank side");
    lift_ = b.differential("x", "m", 0.0, 1e-3, "poppet lift");
    speed_ = b.differential("v", "m/s", 0.0, 0.1, "poppet velocity");
    // The contacts let the poppet into its seat and stop by tens of micrometres under load;
    // a tenth of a millimetre more means the contact law is being pushed past its use.
    b.range(lift_, Bounds::closed(0.0, max_lift_), 0.1e-3,
            "the poppet moves between its seat and its stop", "0 <= x <= max_lift (within 0.1 mm)");
    flow_ = b.observable("flow", "m^3/s", "flow from inlet to outlet");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    constexpr double kContactStiffness = 1e7;  // N/m: steel poppet on its seat
    constexpr double kContactWidth = 1e-6;     // m over which contact builds up
    const S& lift = x.value(lift_);
    const S& speed = x.value(speed_);
    const S dp = x.across(inlet_) - x.across(outlet_);
    const S contacts = kContactStiffness * (smooth_ramp(S(-lift), kContactWidth) -
                                            smooth_ramp(S(lift - max_lift_), kContactWidth));
    const S net_force =
        dp * seat_area_ - stiffness_ * lift - preload_ - damping_ * speed + contacts;
    x.set_residual(speed_, mass_ * x.derivative(speed_) - net_force);
    x.set_residual(lift_, x.derivative(lift_) - speed);
    const S area = seat_perimeter_ * smooth_ramp(lift, kContactWidth);
    const S density_ratio = fluid_.density_ratio(0.5 * (x.across(inlet_) + x.across(outlet_)));
    const S q = density_ratio *
                regularized_turbulent_flow(dp, S(discharge_ * area),
                                           S(fluid_.reference_density() * density_ratio), 1e3);
    x.add_through(inlet_, q);
    x.add_through(outlet_, -q);
    x.observe(flow_, q);
  }

 private:
  FluidProperties fluid_;
  double seat_area_ = 0.0, seat_perimeter_ = 0.0, preload_ = 0.0, stiffness_ = 0.0;
  double mass_ = 0.0, damping_ = 0.0, max_lift_ = 0.0, discharge_ = 0.0;
  PortId inlet_, outlet_;
  VarId lift_, speed_;
  ObservableId flow_;
};

}  // namespace relief

HPSIM_REGISTER_COMPONENT(relief::ReliefValve, "hydraulic.relief_valve")
HPSIM_PLUGIN("relief_valve")
