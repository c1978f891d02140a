#include "framework/registry.hpp"

namespace hpsim {

// A point mass on one axis (positive up when gravity is on).
//   f = m dv/dt + m g      f: force from the net on the mass, g only with gravity
//   dx/dt = v
class Mass final : public ComponentBase<Mass> {
 public:
  static constexpr const char* kDescription =
      "Point mass on one translational axis; positive direction is up when gravity is on.\n"
      "  m dv/dt = f - m g      f: sum of forces from the net at port p\n"
      "  dx/dt = v";

  explicit Mass(Builder& b) {
    mass_ = b.real("mass", "kg", std::nullopt, Bounds::positive(), "mass");
    const bool gravity = b.boolean("gravity", false, "weight m g acts along -x");
    weight_ = gravity ? mass_ * kStandardGravity : 0.0;
    const double x0 = b.real("x0", "m", 0.0, Bounds::any(), "initial position");
    const double v0 = b.real("v0", "m/s", 0.0, Bounds::any(), "initial velocity");
    port_ = b.port("p", Domain::kTranslational, "flange");
    b.uses_across_derivative(port_);
    b.across_start(port_, v0);
    position_ = b.differential("x", "m", x0, 0.1, "position");
    acceleration_ = b.observable("a", "m/s^2", "acceleration");
    velocity_ = b.observable("v", "m/s", "velocity");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& v = x.across(port_);
    x.add_through(port_, mass_ * x.across_derivative(port_) + weight_);
    x.set_residual(position_, x.derivative(position_) - v);
    x.observe(acceleration_, x.across_derivative(port_));
    x.observe(velocity_, v);
  }

 private:
  double mass_ = 0.0;
  double weight_ = 0.0;
  PortId port_;
  VarId position_;
  ObservableId acceleration_, velocity_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Mass, "translational.mass")
