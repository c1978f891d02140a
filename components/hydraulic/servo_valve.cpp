#include "components/common/smooth.hpp"
#include "components/hydraulic/fluid_properties.hpp"
#include "components/hydraulic/turbulent_flow.hpp"
#include "components/hydraulic/two_port.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// 4/3 servo valve; equations in kDescription (hpsim describe hydraulic.servo_valve).
class ServoValve final : public ComponentBase<ServoValve> {
 public:
  static constexpr const char* kDescription =
      "4/3 servo valve, zero dead band (paper Eqs. 35-40). Command u in [-1, 1].\n"
      "  spool: x'' + 2 zeta wn x' + wn^2 x = wn^2 sat(u)   (Eq. 37 with the sign corrected)\n"
      "  opening xo = sat(x_h); x_h follows x through a play of width hysteresis (Eq. 40)\n"
      "  xo > 0: P->A, B->T open, area A_max xo;  xo < 0: P->B, A->T, area A_max |xo|\n"
      "  edge flow q = (rho/rho0) Cq A sqrt(2/rho) dp/(dp^2 + dp_t^2)^(1/4), plus leakage\n"
      "  sat(): clamp to [-1, 1], corners rounded over 0.01; fully open for |x| >= 1.005";

  explicit ServoValve(Builder& b) : fluid_(b) {
    natural_frequency_ = b.real("natural_frequency", "rad/s", 100.0, Bounds::positive(),
                                "spool natural frequency wn");
    damping_ratio_ =
        b.real("damping_ratio", "1", 0.8, Bounds::positive(), "spool damping ratio zeta");
    max_area_ = b.real("max_area", "m^2", std::nullopt, Bounds::positive(),
                       "flow area of one edge at full opening");
    cq_ = b.real("cq", "1", 0.67, Bounds::open_closed(0.0, 1.0), "discharge coefficient");
    leakage_ = b.real("leakage_fraction", "1", 1e-4, Bounds::closed(0.0, 1.0),
                      "leakage area of a closed edge, as a fraction of max_area");
    transition_ = b.real("transition_pressure", "Pa", 1e4, Bounds::positive(),
                         "pressure drop of the laminar-turbulent transition");
    hysteresis_ = b.real("hysteresis", "1", 0.0, Bounds::closed(0.0, 0.5),
                         "play between spool and opening, fraction of full stroke");
    play_time_ = b.real("hysteresis_time", "s", 1e-3, Bounds::positive(),
                        "time constant with which the opening catches up across the play");
    p_ = b.port("P", Domain::kHydraulic, "supply");
    t_ = b.port("T", Domain::kHydraulic, "tank / return");
    a_ = b.port("A", Domain::kHydraulic, "work port A");
    b_ = b.port("B", Domain::kHydraulic, "work port B");
    command_ = b.signal_input("u", "normalized command in [-1, 1]");
    b.signal_unit(command_, "1");
    position_ = b.differential("x", "1", 0.0, 1.0, "spool position, fraction of full stroke");
    speed_ = b.differential("x_rate", "1/s", 0.0, natural_frequency_, "spool velocity");
    // The spool model has no end stops: an overshoot past the stroke (a lightly damped
    // spool driven hard) is a position the real spool cannot take.
    b.range(position_, Bounds::closed(-1.0, 1.0), 0.05,
            "the spool has a stroke of +-1: beyond it the valve would be on its end stop",
            "|x| <= 1 (within 0.05)");
    if (hysteresis_ > 0.0) played_ = b.differential("x_h", "1", 0.0, 1.0, "spool after the play");
    opening_ = b.observable("opening", "1", "effective opening in [-1, 1]");
    flow_a_ = b.observable("flow_A", "m^3/s", "flow out of port A (P->A minus A->T)");
    flow_b_ = b.observable("flow_B", "m^3/s", "flow out of port B (P->B minus B->T)");
    flow_p_ = b.observable("flow_P", "m^3/s", "flow in at P");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    // Openings saturate exactly at +-1 from |x| = 1 + w/2; the command is limited just
    // beyond that so a saturated command opens the valve fully and the spool cannot wind up.
    constexpr double kSaturationWidth = 0.01;
    constexpr double kCommandLimit = 1.0 + kSaturationWidth;
    const S& position = x.value(position_);
    const S& speed = x.value(speed_);
    const double wn = natural_frequency_;
    const S command = kCommandLimit * smooth_symmetric_clamp(S(x.signal(command_)) / kCommandLimit,
                                                             kSaturationWidth);
    x.set_residual(position_, x.derivative(position_) - speed);
    x.set_residual(speed_, x.derivative(speed_) - (wn * wn * (command - position) -
                                                   2.0 * damping_ratio_ * wn * speed));
    S seen = position;
    if (hysteresis_ > 0.0) {
      const S& played = x.value(played_);
      const S gap = position - played;
      const S half_play = S(0.5 * hysteresis_);
      const S excess = gap - smooth_symmetric_clamp(gap / half_play, kSaturationWidth) * half_play;
      x.set_residual(played_, x.derivative(played_) - excess / play_time_);
      seen = played;
    }
    const S opening = smooth_symmetric_clamp(seen, kSaturationWidth);
    // Edge areas are exact for |opening| >= w/2; the rounding leaves a lap of w/8 of the
    // full area on each edge at the centre, of the order of the leakage.
    const S forward = smooth_ramp(opening + 0.5 * kSaturationWidth, kSaturationWidth) + leakage_;
    const S reverse = smooth_ramp(-opening + 0.5 * kSaturationWidth, kSaturationWidth) + leakage_;
    const S q_pa = edge_flow(x, p_, a_, forward);
    const S q_bt = edge_flow(x, b_, t_, forward);
    const S q_pb = edge_flow(x, p_, b_, reverse);
    const S q_at = edge_flow(x, a_, t_, reverse);
    apply_flow(x, p_, a_, q_pa);
    apply_flow(x, b_, t_, q_bt);
    apply_flow(x, p_, b_, q_pb);
    apply_flow(x, a_, t_, q_at);
    x.observe(opening_, opening);
    x.observe(flow_a_, q_pa - q_at);
    x.observe(flow_b_, q_pb - q_bt);
    x.observe(flow_p_, q_pa + q_pb);
  }

 private:
  // The flow of the edge from port `upstream` to port `downstream` at `opening`.
  template <class S>
  S edge_flow(const Equations<S>& x, PortId upstream, PortId downstream, const S& opening) const {
    return fluid_.restriction_flow(x.across(upstream), x.across(downstream), [&](const S& density) {
      return regularized_turbulent_flow(pressure_drop(x, upstream, downstream),
                                        S(cq_ * max_area_ * opening), density, transition_);
    });
  }

  FluidProperties fluid_;
  double natural_frequency_ = 0.0, damping_ratio_ = 0.0, max_area_ = 0.0, cq_ = 0.0;
  double leakage_ = 0.0, transition_ = 0.0, hysteresis_ = 0.0, play_time_ = 0.0;
  PortId p_, t_, a_, b_, command_;
  VarId position_, speed_, played_;
  ObservableId opening_, flow_a_, flow_b_, flow_p_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::ServoValve, "hydraulic.servo_valve")
