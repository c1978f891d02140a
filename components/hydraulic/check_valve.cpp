#include <fmt/format.h>

#include <numbers>

#include "components/common/smooth.hpp"
#include "components/hydraulic/fluid_properties.hpp"
#include "components/hydraulic/two_port.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Check valve; equations in kDescription (hpsim describe hydraulic.check_valve).
class CheckValve final : public ComponentBase<CheckValve> {
 public:
  static constexpr const char* kDescription =
      "Check valve (paper Eqs. 9-12), flow from a to b once dp = p_a - p_b > p_crack.\n"
      "  law gradient: q = grad (dp - p_crack)                                 (Eq. 11)\n"
      "  law orifice:  xv = (dp - p_crack)/(p_sat - p_crack) clipped to [0, 1] (Eq. 9)\n"
      "                q = (rho/rho0) cd xv A_max sqrt(2 dp/rho)                (Eqs. 10, 12)\n"
      "Corners rounded over transition_pressure above p_crack (and below p_sat): q = 0 up to\n"
      "p_crack, the laws exact from p_crack + transition_pressure (C1, no event).\n"
      "hysteresis > 0 makes it a two-mode switch (events): opens at p_crack, closes at\n"
      "p_crack - hysteresis, with the open law shifted down by the hysteresis.";

  explicit CheckValve(Builder& b) : fluid_(b) {
    gradient_law_ = b.choice("law", {"gradient", "orifice"}, "gradient", "flow law") == "gradient";
    cracking_ = b.real("cracking_pressure", "Pa", std::nullopt, Bounds::non_negative(),
                       "pressure difference at which the valve starts to open");
    transition_ = b.real("transition_pressure", "Pa", 1e3, Bounds::positive(),
                         "width over which the corners of the law are rounded");
    hysteresis_ = b.real("hysteresis", "Pa", 0.0, Bounds::non_negative(),
                         "closing pressure below cracking (0: no hysteresis, no events)");
    // Open, the valve passes flow down to dp = cracking - hysteresis: below 0 that is flow
    // from a to b against the pressure (and the orifice law's sqrt of a negative dp).
    b.require(hysteresis_ == 0.0 || cracking_ > 0.0, "hysteresis",
              "hysteresis > 0 needs a cracking_pressure > 0 (it closes the valve at "
              "cracking_pressure - hysteresis, which must not be below dp = 0)");
    b.require(hysteresis_ <= cracking_, "hysteresis",
              fmt::format("hysteresis ({:g} Pa) must not exceed cracking_pressure ({:g} Pa): the "
                          "open valve would pass flow from a to b down to dp = {:g} Pa < 0",
                          hysteresis_, cracking_, cracking_ - hysteresis_));
    if (gradient_law_) {
      gradient_ = b.real("gradient", "m^3/s/Pa", std::nullopt, Bounds::positive(),
                         "flow gradient above cracking, e.g. 1 L/min/bar");
    } else {
      saturation_ = b.real("saturation_pressure", "Pa", std::nullopt, Bounds::positive(),
                           "pressure difference at which the valve is fully open");
      b.require(saturation_ > cracking_, "saturation_pressure",
                "saturation pressure must be above the cracking pressure");
      b.require(2.0 * transition_ <= saturation_ - cracking_, "transition_pressure",
                fmt::format("transition_pressure ({:g} Pa) must be at most half of "
                            "saturation_pressure - cracking_pressure ({:g} Pa): both corners "
                            "of the opening are rounded inside that range",
                            transition_, saturation_ - cracking_));
      const double diameter = b.real("diameter", "m", std::nullopt, Bounds::positive(),
                                     "diameter of the fully open flow area");
      max_area_ = std::numbers::pi / 4.0 * diameter * diameter;
      discharge_ = b.real("cd", "1", 0.7, Bounds::open_closed(0.0, 1.0), "discharge coefficient");
    }
    a_ = b.port("a", Domain::kHydraulic, "inlet");
    b_ = b.port("b", Domain::kHydraulic, "outlet");
    flow_ = b.observable("flow", "m^3/s", "flow from a to b (at reference density)");
    pressure_drop_ = b.observable("dp", "Pa", "pressure drop p_a - p_b");
    if (!gradient_law_) opening_ = b.observable("opening", "1", "fractional opening xv");
    if (hysteresis_ > 0.0) {
      open_ = b.mode("open", 0.0, "1 while open");
      b.zero_crossing("switch");
    }
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S dp = pressure_drop(x, a_, b_);
    const bool closed = hysteresis_ > 0.0 && x.mode(open_) < 0.5;
    const double threshold = hysteresis_ > 0.0 ? cracking_ - hysteresis_ : cracking_;
    S q(0.0);
    S opening(0.0);
    if (!closed) {
      if (gradient_law_) {
        q = gradient_ * smooth_onset(dp - threshold, transition_);
      } else {
        opening = smooth_unit_clamp((dp - threshold) / (saturation_ - cracking_),
                                    transition_ / (saturation_ - cracking_));
        if (opening > 0.0) {
          q = fluid_.restriction_flow(x.across(a_), x.across(b_), [&](const S& density) {
            return discharge_ * max_area_ * opening * sqrt(2.0 * dp / density);
          });
        }
      }
    }
    apply_flow(x, a_, b_, q);
    x.observe(flow_, q);
    x.observe(pressure_drop_, dp);
    if (!gradient_law_) x.observe(opening_, opening);
  }

  // Closed: dp - p_crack (rising: opens). Open: (p_crack - hysteresis) - dp (rising: closes).
  void zero_crossings(const LocalState& x, std::span<double> g) const override {
    const double dp = pressure_drop(x, a_, b_);
    g[0] = x.mode(open_) > 0.5 ? (cracking_ - hysteresis_) - dp : dp - cracking_;
  }

  void on_zero_crossing(int, int direction, const LocalState& x, Modes& modes) const override {
    if (direction > 0) modes.set(open_, x.mode(open_) > 0.5 ? 0.0 : 1.0);
  }

  void initialize_modes(const LocalState& x, Modes& modes) const override {
    if (hysteresis_ > 0.0) modes.set(open_, pressure_drop(x, a_, b_) > cracking_ ? 1.0 : 0.0);
  }

 private:
  FluidProperties fluid_;
  bool gradient_law_ = true;
  double cracking_ = 0.0, transition_ = 0.0, hysteresis_ = 0.0, gradient_ = 0.0;
  double saturation_ = 0.0, max_area_ = 0.0, discharge_ = 0.0;
  PortId a_, b_;
  ObservableId flow_, pressure_drop_, opening_;
  ModeId open_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::CheckValve, "hydraulic.check_valve")
