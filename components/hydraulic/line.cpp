#include <numbers>

#include "components/hydraulic/fluid_properties.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Lumped hose or pipe; equations in kDescription (hpsim describe hydraulic.line).
class Line final : public ComponentBase<Line> {
 public:
  static constexpr const char* kDescription =
      "Hose / pipe, lumped: compliance at mid-length, half the resistance on each side.\n"
      "  each half: dp = R_l q + R_t q|q|  ->  q = 2 dp / (R_l + sqrt(R_l^2 + 4 R_t |dp|))\n"
      "  R_l = 128 mu (L/2)/(pi d^4) (laminar),  R_t = f (L/2) rho/(2 d A^2) (turbulent)\n"
      "  q_a - q_b = (rho/rho0) V/E(p_m) dp_m/dt,  V = A L  (formulation volume: no rho/rho0)\n"
      "Fluid inertia is neglected (lines short against the wavelengths of interest).";

  explicit Line(Builder& b) : storage_(b) {
    const double diameter =
        b.real("diameter", "m", std::nullopt, Bounds::positive(), "inner diameter");
    const double length = b.real("length", "m", std::nullopt, Bounds::positive(), "length");
    const double friction = b.real("friction_factor", "1", 0.03, Bounds::positive(),
                                   "Darcy friction factor of the turbulent part");
    const double viscosity =
        b.fluid_real("viscosity", "viscosity", "m^2/s", Bounds::positive(), "kinematic viscosity");
    const double p0 =
        b.real("p0", "Pa", kAtmosphericPressure, Bounds::positive(), "initial pressure (absolute)");
    const double area = std::numbers::pi / 4.0 * diameter * diameter;
    const double half = 0.5 * length;
    volume_ = area * length;
    laminar_ = 128.0 * viscosity * storage_.fluid().reference_density() * half /
               (std::numbers::pi * std::pow(diameter, 4));
    turbulent_ =
        friction * half * storage_.fluid().reference_density() / (2.0 * diameter * area * area);
    a_ = b.port("a", Domain::kHydraulic, "end a");
    b_ = b.port("b", Domain::kHydraulic, "end b");
    middle_ = b.differential("p_mid", "Pa", p0, std::max(p0, 1e5), "pressure at mid-length");
    declare_pressure_range(b, middle_);
    flow_a_ = b.observable("flow_a", "m^3/s", "flow entering at a");
    flow_b_ = b.observable("flow_b", "m^3/s", "flow leaving at b");
    mass_ = b.observable("mass", "kg", "fluid mass in the line");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& p_mid = x.value(middle_);
    const S q_in = half_flow(x.across(a_) - p_mid);
    const S q_out = half_flow(p_mid - x.across(b_));
    x.add_through(a_, q_in);
    x.add_through(b_, -q_out);
    x.set_residual(
        middle_, storage_.flow(p_mid, x.derivative(middle_), S(volume_), S(0.0)) - (q_in - q_out));
    x.observe(flow_a_, q_in);
    x.observe(flow_b_, q_out);
    x.observe(mass_, storage_.mass(p_mid, S(volume_)));
  }

 private:
  template <class S>
  S half_flow(const S& dp) const {
    return 2.0 * dp / (laminar_ + sqrt(laminar_ * laminar_ + 4.0 * turbulent_ * abs(dp)));
  }

  FluidStorage storage_;
  double volume_ = 0.0, laminar_ = 0.0, turbulent_ = 0.0;
  PortId a_, b_;
  VarId middle_;
  ObservableId flow_a_, flow_b_, mass_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Line, "hydraulic.line")
