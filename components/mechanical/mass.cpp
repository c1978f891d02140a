#include "components/mechanical/axis.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Point mass or inertia; equations in kDescription (translational.mass, rotational.inertia).
template <class Axis>
class Inertia final : public ComponentBase<Inertia<Axis>> {
 public:
  static constexpr const char* kDescription =
      Axis::kHasGravity
          ? "Point mass on one translational axis; positive direction is up when gravity is on.\n"
            "  m dv/dt = f - m g      f: sum of forces from the net at port p\n"
            "  dx/dt = v"
          : "Rotating inertia.\n"
            "  J dw/dt = torque      torque: sum of torques from the net at port p\n"
            "  dphi/dt = w";

  explicit Inertia(Builder& b) {
    inertia_ = b.real(Axis::kInertia, Axis::kInertiaUnit, std::nullopt, Bounds::positive(),
                      Axis::kInertia);
    if constexpr (Axis::kHasGravity) {
      const bool gravity = b.boolean("gravity", false, "weight m g acts along -x");
      weight_ = gravity ? inertia_ * kStandardGravity : 0.0;
    }
    const double x0 = b.real(std::string(Axis::kPosition) + "0", Axis::kPositionUnit, 0.0,
                             Bounds::any(), "initial position");
    const double v0 = b.real(std::string(Axis::kVelocity) + "0", Axis::kVelocityUnit, 0.0,
                             Bounds::any(), "initial velocity");
    port_ = b.port("p", Axis::kDomain, "flange");
    b.uses_across_derivative(port_);
    b.across_start(port_, v0);
    position_ = b.differential(Axis::kPosition, Axis::kPositionUnit, x0, Axis::kPositionNominal,
                               "position");
    acceleration_ = b.observable(Axis::kAcceleration, Axis::kAccelerationUnit, "acceleration");
    velocity_ = b.observable(Axis::kVelocity, Axis::kVelocityUnit, "velocity");
    energy_ = b.observable("energy", "J", "kinetic plus potential energy (m g x)");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& v = x.across(port_);
    x.add_through(port_, inertia_ * x.across_derivative(port_) + weight_);
    x.set_residual(position_, x.derivative(position_) - v);
    x.observe(acceleration_, x.across_derivative(port_));
    x.observe(velocity_, v);
    x.observe(energy_, 0.5 * inertia_ * v * v + weight_ * x.value(position_));
  }

 private:
  double inertia_ = 0.0;
  double weight_ = 0.0;
  PortId port_;
  VarId position_;
  ObservableId acceleration_, velocity_, energy_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Inertia<hpsim::TranslationalAxis>, "translational.mass")
HPSIM_REGISTER_COMPONENT(hpsim::Inertia<hpsim::RotationalAxis>, "rotational.inertia")
