// What the rigid bodies (vehicle.rigid_body, vehicle.planar_body) share: their weight
// switch, the attachment port through which a body imposes a point's velocity on a net
// and takes the net's force, and the attachment's acceleration as an observable and,
// for controllers, a signal.
#pragma once

#include <fmt/format.h>

#include <string>

#include "framework/core/component.hpp"
#include "framework/core/domain.hpp"

namespace hpsim {

// The `gravity` parameter: the acceleration of the body's weight along world -z.
inline double declare_body_gravity(Builder& b) {
  return b.boolean("gravity", true, "weight along world -z") ? kStandardGravity : 0.0;
}

// The `acceleration_outputs` parameter: whether each attachment's acceleration is also a
// signal output.
inline bool declare_acceleration_outputs(Builder& b) {
  return b.boolean(
      "acceleration_outputs", false,
      "give each attachment a signal output a<k> of its acceleration az<k> (for controllers)");
}

// A translational port on which the body imposes its point's velocity; the force the net
// applies to the body there is the algebraic unknown f<port>.
class ImposedVelocityPort {
 public:
  ImposedVelocityPort() = default;
  ImposedVelocityPort(Builder& b, const std::string& name, const std::string& description) {
    port_ = b.port(name, Domain::kTranslational, description);
    b.imposes_across(port_);
    force_ = b.algebraic(fmt::format("f{}", name), "N", 0.0, 1e3,
                         fmt::format("force the net applies at {}", name));
  }

  // Imposes `velocity` on the net; returns the force the net applies to the body.
  template <class S>
  S impose(Equations<S>& x, const S& velocity) const {
    const S force = x.value(force_);
    x.add_through(port_, force);
    x.set_residual(force_, x.across(port_) - velocity);
    return force;
  }

 private:
  PortId port_;
  VarId force_;
};

// The acceleration of attachment k along its vertical port: observable az<k> and, with
// acceleration_outputs, signal output a<k>.
class AttachmentAcceleration {
 public:
  AttachmentAcceleration() = default;
  AttachmentAcceleration(Builder& b, std::size_t k, const std::string& description,
                         bool signal_output)
      : signal_output_(signal_output) {
    observable_ = b.observable(fmt::format("az{}", k), "m/s^2", description);
    if (signal_output_) {
      output_ = b.signal_output(fmt::format("a{}", k), fmt::format("az{} as a signal [m/s^2]", k));
    }
  }

  template <class S>
  void record(Equations<S>& x, const S& acceleration) const {
    x.observe(observable_, acceleration);
    if (signal_output_) x.set_output(output_, acceleration);
  }

 private:
  bool signal_output_ = false;
  ObservableId observable_;
  PortId output_;
};

}  // namespace hpsim
