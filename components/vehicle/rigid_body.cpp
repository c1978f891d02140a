#include <fmt/format.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "components/vehicle/body_attachment.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Rigid body, 6 DOF; equations in kDescription (hpsim describe vehicle.rigid_body).
// Paper Eqs. 20-22 and 30-32 (the truck's sprung mass) in their general form, axes as in
// ISO 8855: where the paper writes the small-angle form (Eqs. 30-32 sum forces times lever
// arms), this is the same to first order; the coupling terms of Eqs. 20-22 are the
// omega x v terms.
class RigidBody final : public ComponentBase<RigidBody> {
 public:
  static constexpr const char* kDescription =
      "Rigid body, 6 DOF; x forward, y left, z up; ZYX Euler angles (psi, theta, phi).\n"
      "  m (dv/dt + omega x v) = sum F_k + m R^T g          (body axes, v = (u, v, w))\n"
      "    carried_mass (wheels moving with the body along x, y) adds to m in the x and y rows\n"
      "    and in the omega x v terms of the z row, so those terms still do no work\n"
      "  I domega/dt + omega x (I omega) = sum r_k x F_k    (omega = (p, q, r))\n"
      "  phi' = p + (q sin phi + r cos phi) tan theta,  theta' = q cos phi - r sin phi,\n"
      "  psi' = (q sin phi + r cos phi)/cos theta,  (X, Y, Z)' = R v\n"
      "  attachment k at r_k: ports x<k>, y<k> along the body axes and z<k> along world\n"
      "  vertical d = R^T e_Z (z_ports: world) or body z (z_ports: body, the default); each\n"
      "  imposes d . (v + omega x r_k) on its net and applies the net's force f along d;\n"
      "  world vertical, d = (-sin theta, cos theta sin phi, cos theta cos phi), suits a wheel\n"
      "  moving vertically on its tyre: along body z a pitched body at speed U would see a\n"
      "  spurious U sin theta between mount and wheel\n"
      "  az<k> = d . (a + omega' x r_k + omega x (omega x r_k)), the attachment's inertial\n"
      "  acceleration along d: an observable, and signal output a<k> if acceleration_outputs";

  explicit RigidBody(Builder& b) {
    mass_ = b.real("mass", "kg", std::nullopt, Bounds::positive(), "mass");
    // Masses that follow the body along x and y but have their own vertical DOF (a
    // vehicle's wheels): they add to the body's mass in the x and y balances.
    horizontal_mass_ = mass_ + b.real("carried_mass", "kg", 0.0, Bounds::non_negative(),
                                      "mass carried along x and y only (the wheels)");
    inertia_[0] = b.real("inertia_xx", "kg*m^2", std::nullopt, Bounds::positive(), "roll inertia");
    inertia_[1] = b.real("inertia_yy", "kg*m^2", std::nullopt, Bounds::positive(), "pitch inertia");
    inertia_[2] = b.real("inertia_zz", "kg*m^2", std::nullopt, Bounds::positive(), "yaw inertia");
    inertia_xz_ = b.real("inertia_xz", "kg*m^2", 0.0, Bounds::any(), "product of inertia");
    b.require(inertia_xz_ * inertia_xz_ < inertia_[0] * inertia_[2], "inertia_xz",
              "makes the inertia tensor not positive definite (needs I_xz^2 < I_xx I_zz)");
    gravity_ = declare_body_gravity(b);
    acceleration_outputs_ = declare_acceleration_outputs(b);
    world_vertical_ports_ =
        b.choice("z_ports", {"body", "world"}, "body",
                 "direction of the z<k> ports: world vertical or body z") == "world";
    const double start_velocity[3] = {
        b.real("u0", "m/s", 0.0, Bounds::any(), "initial forward speed"),
        b.real("v0", "m/s", 0.0, Bounds::any(), "initial lateral velocity"),
        b.real("w0", "m/s", 0.0, Bounds::any(), "initial vertical velocity")};
    const double start_rate[3] = {b.real("p0", "rad/s", 0.0, Bounds::any(), "initial roll rate"),
                                  b.real("q0", "rad/s", 0.0, Bounds::any(), "initial pitch rate"),
                                  b.real("r0", "rad/s", 0.0, Bounds::any(), "initial yaw rate")};
    const double z0 = b.real("z0", "m", 0.0, Bounds::any(), "initial height of the CG");
    const std::vector<double> xs = b.real_list("points_x", "m", std::nullopt, Bounds::any(),
                                               "attachment x coordinates (from the CG)");
    const std::vector<double> ys =
        b.real_list("points_y", "m", std::nullopt, Bounds::any(), "attachment y coordinates");
    const std::vector<double> zs =
        b.real_list("points_z", "m", std::nullopt, Bounds::any(), "attachment z coordinates");
    b.require(xs.size() == ys.size() && ys.size() == zs.size() && !xs.empty(), "points_z",
              "points_x, points_y and points_z must be non-empty lists of equal length");
    const char* names[3] = {"u", "v", "w"};
    for (int i = 0; i < 3; ++i) {
      velocity_[i] = b.differential(names[i], "m/s", start_velocity[i], 1.0, "body-axis velocity");
      // With world-vertical ports a pitched body at speed rests at w = u tan(theta), not at
      // its start value: the body damps its world vertical velocity itself in the settle.
      if (i < 2 || !world_vertical_ports_) b.kinetic(velocity_[i]);
    }
    const char* rates[3] = {"p", "q", "r"};
    for (int i = 0; i < 3; ++i) {
      rate_[i] =
          b.differential(rates[i], "rad/s", start_rate[i], 0.1, "body-axis angular velocity");
      b.kinetic(rate_[i]);
    }
    const char* angles[3] = {"roll", "pitch", "yaw"};
    for (int i = 0; i < 3; ++i)
      angle_[i] = b.differential(angles[i], "rad", 0.0, 0.01, "Euler angle");
    const char* positions[3] = {"X", "Y", "Z"};
    for (int i = 0; i < 3; ++i) {
      position_[i] =
          b.differential(positions[i], "m", i == 2 ? z0 : 0.0, 0.1, "CG position (world)");
    }
    for (std::size_t k = 0; k < xs.size(); ++k) {
      Point point;
      point.offset = {xs[k], ys[k], zs[k]};
      const char* axes = "xyz";
      for (int a = 0; a < 3; ++a) {
        const std::string name = fmt::format("{}{}", axes[a], k + 1);
        const std::string direction = a < 2 || !world_vertical_ports_
                                          ? fmt::format("along body {}", axes[a])
                                          : std::string("along world vertical");
        point.axis[a] =
            ImposedVelocityPort(b, name, fmt::format("attachment {}, {}", k + 1, direction));
      }
      point.acceleration = AttachmentAcceleration(
          b, k + 1,
          fmt::format("inertial acceleration of attachment {} along port z{}", k + 1, k + 1),
          acceleration_outputs_);
      points_.push_back(point);
    }
    const char* accelerations[3] = {"ax", "ay", "az"};
    for (int i = 0; i < 3; ++i) {
      acceleration_[i] =
          b.observable(accelerations[i], "m/s^2", "inertial acceleration, body axes");
    }
    const char* angular[3] = {"roll_acc", "pitch_acc", "yaw_acc"};
    for (int i = 0; i < 3; ++i) {
      angular_acceleration_[i] =
          b.observable(angular[i], "rad/s^2", "body-axis angular acceleration");
    }
    energy_ = b.observable("energy", "J", "kinetic + potential energy");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S u = x.value(velocity_[0]), v = x.value(velocity_[1]), w = x.value(velocity_[2]);
    const S p = x.value(rate_[0]), q = x.value(rate_[1]), r = x.value(rate_[2]);
    const S phi = x.value(angle_[0]), theta = x.value(angle_[1]), psi = x.value(angle_[2]);
    const S sin_phi = sin(phi), cos_phi = cos(phi), sin_theta = sin(theta), cos_theta = cos(theta);
    const S sin_psi = sin(psi), cos_psi = cos(psi);
    S force[3] = {S(0.0), S(0.0), S(0.0)};
    S moment[3] = {S(0.0), S(0.0), S(0.0)};
    const S z_direction[3] = {world_vertical_ports_ ? -sin_theta : S(0.0),
                              world_vertical_ports_ ? cos_theta * sin_phi : S(0.0),
                              world_vertical_ports_ ? cos_theta * cos_phi : S(1.0)};
    for (const Point& point : points_) {
      const double* o = point.offset.data();
      const S point_velocity[3] = {u + q * o[2] - r * o[1], v + r * o[0] - p * o[2],
                                   w + p * o[1] - q * o[0]};
      S f[3];
      for (int a = 0; a < 2; ++a) f[a] = point.axis[a].impose(x, point_velocity[a]);
      const S vertical_force = point.axis[2].impose(x, z_direction[0] * point_velocity[0] +
                                                           z_direction[1] * point_velocity[1] +
                                                           z_direction[2] * point_velocity[2]);
      f[2] = S(0.0);
      for (int a = 0; a < 3; ++a) f[a] += vertical_force * z_direction[a];
      for (int a = 0; a < 3; ++a) force[a] += f[a];
      moment[0] += o[1] * f[2] - o[2] * f[1];
      moment[1] += o[2] * f[0] - o[0] * f[2];
      moment[2] += o[0] * f[1] - o[1] * f[0];
    }
    // Gravity in body axes: R^T (0, 0, -g).
    const S gravity[3] = {gravity_ * sin_theta, -gravity_ * sin_phi * cos_theta,
                          -gravity_ * cos_phi * cos_theta};
    const S acceleration[3] = {x.derivative(velocity_[0]) + q * w - r * v,
                               x.derivative(velocity_[1]) + r * u - p * w,
                               x.derivative(velocity_[2]) + p * v - q * u};
    // The carried mass moves with the body along x and y: it takes part in the x and y
    // balances and, so that the Coriolis terms still do no work, in the w equation's
    // omega x v terms; the vertical inertia and weight are the body's own.
    const double carried = horizontal_mass_;
    x.set_residual(velocity_[0], carried * acceleration[0] - mass_ * gravity[0] - force[0]);
    x.set_residual(velocity_[1], carried * acceleration[1] - mass_ * gravity[1] - force[1]);
    // World velocity R v, R = Rz(psi) Ry(theta) Rx(phi).
    const S world[3] = {
        cos_psi * cos_theta * u + (cos_psi * sin_theta * sin_phi - sin_psi * cos_phi) * v +
            (cos_psi * sin_theta * cos_phi + sin_psi * sin_phi) * w,
        sin_psi * cos_theta * u + (sin_psi * sin_theta * sin_phi + cos_psi * cos_phi) * v +
            (sin_psi * sin_theta * cos_phi - cos_psi * sin_phi) * w,
        -sin_theta * u + cos_theta * sin_phi * v + cos_theta * cos_phi * w};
    // In `start: settle` (zero otherwise): w is not kinetic with world ports, because a
    // pitched body at speed rests at w = u tan(theta); what must come to rest is Z'.
    const S settle_force = world_vertical_ports_ ? x.settling_damping() * world[2] : S(0.0);
    x.set_residual(velocity_[2], mass_ * (x.derivative(velocity_[2]) - gravity[2]) +
                                     carried * (p * v - q * u) - force[2] + settle_force);
    // I omega' + omega x (I omega) = M, with the xz product of inertia.
    const double ixx = inertia_[0], iyy = inertia_[1], izz = inertia_[2], ixz = inertia_xz_;
    const S dp = x.derivative(rate_[0]), dq = x.derivative(rate_[1]), dr = x.derivative(rate_[2]);
    const S h[3] = {ixx * p - ixz * r, iyy * q, izz * r - ixz * p};
    x.set_residual(rate_[0], ixx * dp - ixz * dr + (q * h[2] - r * h[1]) - moment[0]);
    x.set_residual(rate_[1], iyy * dq + (r * h[0] - p * h[2]) - moment[1]);
    x.set_residual(rate_[2], izz * dr - ixz * dp + (p * h[1] - q * h[0]) - moment[2]);
    x.set_residual(angle_[0], x.derivative(angle_[0]) -
                                  (p + (q * sin_phi + r * cos_phi) * sin_theta / cos_theta));
    x.set_residual(angle_[1], x.derivative(angle_[1]) - (q * cos_phi - r * sin_phi));
    x.set_residual(angle_[2], x.derivative(angle_[2]) - (q * sin_phi + r * cos_phi) / cos_theta);
    for (int i = 0; i < 3; ++i) x.set_residual(position_[i], x.derivative(position_[i]) - world[i]);
    if (x.observing() || acceleration_outputs_) {
      // a_k = a + omega' x r_k + omega x (omega x r_k), along the port's direction.
      const S omega[3] = {p, q, r}, omega_rate[3] = {dp, dq, dr};
      for (const Point& point : points_) {
        const double* o = point.offset.data();
        const S spin[3] = {q * o[2] - r * o[1], r * o[0] - p * o[2], p * o[1] - q * o[0]};
        S along = S(0.0);
        for (int i = 0; i < 3; ++i) {
          const int j = (i + 1) % 3, k = (i + 2) % 3;
          const S tangential = omega_rate[j] * o[k] - omega_rate[k] * o[j];
          const S centripetal = omega[j] * spin[k] - omega[k] * spin[j];
          along += z_direction[i] * (acceleration[i] + tangential + centripetal);
        }
        point.acceleration.record(x, along);
      }
    }
    if (x.observing()) {
      for (int i = 0; i < 3; ++i) x.observe(acceleration_[i], acceleration[i]);
      x.observe(angular_acceleration_[0], dp);
      x.observe(angular_acceleration_[1], dq);
      x.observe(angular_acceleration_[2], dr);
      const S kinetic = 0.5 * horizontal_mass_ * (u * u + v * v) + 0.5 * mass_ * w * w +
                        0.5 * (ixx * p * p + iyy * q * q + izz * r * r) - ixz * p * r;
      x.observe(energy_, kinetic + mass_ * gravity_ * x.value(position_[2]));
    }
  }

 private:
  struct Point {
    std::array<double, 3> offset{};
    ImposedVelocityPort axis[3];
    AttachmentAcceleration acceleration;
  };

  double mass_ = 0.0, horizontal_mass_ = 0.0, inertia_xz_ = 0.0, gravity_ = 0.0;
  bool world_vertical_ports_ = false, acceleration_outputs_ = false;
  double inertia_[3] = {0.0, 0.0, 0.0};
  VarId velocity_[3], rate_[3], angle_[3], position_[3];
  std::vector<Point> points_;
  ObservableId acceleration_[3], angular_acceleration_[3], energy_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::RigidBody, "vehicle.rigid_body")
