#include <fmt/format.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "components/vehicle/body_attachment.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Planar rigid body (heave and roll, or heave and pitch); equations in kDescription (hpsim
// describe vehicle.planar_body). vehicle.rigid_body with z_ports: world, restricted to one
// plane at zero forward speed: its velocities in world axes, since in a plane the
// rotation does not couple them; the angle exact, as the rigid body's Euler angles are.
class PlanarBody final : public ComponentBase<PlanarBody> {
 public:
  static constexpr const char* kDescription =
      "Planar rigid body: heave Z and roll (plane: roll, about x) or pitch (plane: pitch,\n"
      "about y), with horizontal: true also the translation along y (roll) or x (pitch).\n"
      "Axes as vehicle.rigid_body: x forward, y left, z up; positive roll lifts the left\n"
      "side, positive pitch lowers the nose. h is the in-plane horizontal axis (y or x),\n"
      "s = +1 for roll, -1 for pitch, and a = s angle the angle from h towards z; the\n"
      "rotation is exact (any angle), the velocities w = Z', v_h = H' in world axes.\n"
      "  attachment k at body offsets (h_k, z_k) from the CG is at r_k from it in the world:\n"
      "    r_hk = h_k cos a - z_k sin a,  r_zk = h_k sin a + z_k cos a\n"
      "  port z<k> (world vertical) imposes w + s rate r_hk on its net; with horizontal, port\n"
      "  y<k> (roll) or x<k> (pitch) imposes v_h - s rate r_zk; each takes the force f its\n"
      "  net applies to the body\n"
      "  m w' = sum f_zk - m g,   m v_h' = sum f_hk (horizontal: true; else H is no unknown)\n"
      "  I rate' = s sum (r_hk f_zk - r_zk f_hk),   angle' = rate\n"
      "  az<k> = w' + s rate' r_hk - rate^2 r_zk, the attachment's vertical acceleration: an\n"
      "  observable, and signal output a<k> if acceleration_outputs\n"
      "  energy = m (w^2 + v_h^2)/2 + I rate^2/2 + m g Z\n"
      "Names follow the plane: roll: p, roll, roll_acc, (v, Y, y<k>, ay);\n"
      "pitch: q, pitch, pitch_acc, (u, X, x<k>, ax).";

  explicit PlanarBody(Builder& b) {
    const bool roll = b.choice("plane", {"roll", "pitch"}, std::nullopt,
                               "plane of motion: roll (y, z; roll about x) or pitch (x, z; "
                               "pitch about y)") == "roll";
    sign_ = roll ? 1.0 : -1.0;
    mass_ = b.real("mass", "kg", std::nullopt, Bounds::positive(), "mass");
    inertia_ = b.real("inertia", "kg*m^2", std::nullopt, Bounds::positive(),
                      "moment of inertia about the CG: about x (roll) or y (pitch)");
    gravity_ = declare_body_gravity(b);
    acceleration_outputs_ = declare_acceleration_outputs(b);
    horizontal_ = b.boolean("horizontal", false,
                            "translation along y (roll) or x (pitch) is a degree of freedom; "
                            "false: the CG moves vertically only");
    const double z0 = b.real("z0", "m", 0.0, Bounds::any(), "initial height of the CG");
    const double w0 = b.real("w0", "m/s", 0.0, Bounds::any(), "initial vertical velocity");
    const double angle0 = b.real("angle0", "rad", 0.0, Bounds::any(), "initial roll or pitch");
    const double rate0 = b.real("rate0", "rad/s", 0.0, Bounds::any(), "initial roll or pitch rate");
    const double horizontal_velocity0 =
        b.real("horizontal_velocity0", "m/s", 0.0, Bounds::any(),
               "initial velocity along y (roll) or x (pitch), with horizontal: true");
    const std::vector<double> xs =
        b.real_list("points_x", "m", std::vector<double>{}, Bounds::any(),
                    "attachment x coordinates from the CG (pitch)");
    const std::vector<double> ys =
        b.real_list("points_y", "m", std::vector<double>{}, Bounds::any(),
                    "attachment y coordinates from the CG (roll)");
    const std::vector<double> zs = b.real_list("points_z", "m", std::nullopt, Bounds::any(),
                                               "attachment z coordinates from the CG");
    const std::string plane = roll ? "roll" : "pitch";
    const std::string axis = roll ? "y" : "x", other_axis = roll ? "x" : "y";
    std::vector<double> offsets = roll ? ys : xs;
    b.require(!zs.empty(), "points_z", "must list at least one attachment");
    b.require((roll ? xs : ys).empty(), "points_" + other_axis,
              fmt::format("a {}-plane body has its attachments at points_{} and points_z; "
                          "points_{} is for plane: {}",
                          plane, axis, other_axis, roll ? "pitch" : "roll"));
    b.require(offsets.size() == zs.size(), "points_" + axis,
              fmt::format("a {}-plane body needs points_{} with as many entries as points_z ({})",
                          plane, axis, zs.size()));
    if (b.describing()) offsets.resize(zs.size(), 0.0);

    vertical_velocity_ = b.differential("w", "m/s", w0, 1.0, "vertical velocity of the CG");
    b.kinetic(vertical_velocity_);
    rate_ =
        b.differential(roll ? "p" : "q", "rad/s", rate0, 0.1, roll ? "roll rate" : "pitch rate");
    b.kinetic(rate_);
    angle_ = b.differential(plane, "rad", angle0, 0.01, roll ? "roll angle" : "pitch angle");
    height_ = b.differential("Z", "m", z0, 0.1, "CG height (world)");
    if (horizontal_) {
      horizontal_velocity_ = b.differential(roll ? "v" : "u", "m/s", horizontal_velocity0, 1.0,
                                            fmt::format("velocity of the CG along world {}", axis));
      b.kinetic(horizontal_velocity_);
      horizontal_position_ = b.differential(roll ? "Y" : "X", "m", 0.0, 0.1,
                                            fmt::format("CG position along world {}", axis));
    }
    for (std::size_t k = 0; k < zs.size(); ++k) {
      Point point;
      point.along = offsets[k];
      point.up = zs[k];
      if (horizontal_) {
        point.horizontal =
            ImposedVelocityPort(b, fmt::format("{}{}", axis, k + 1),
                                fmt::format("attachment {}, along world {}", k + 1, axis));
      }
      point.vertical = ImposedVelocityPort(
          b, fmt::format("z{}", k + 1), fmt::format("attachment {}, along world vertical", k + 1));
      point.acceleration = AttachmentAcceleration(
          b, k + 1, fmt::format("vertical acceleration of attachment {}", k + 1),
          acceleration_outputs_);
      points_.push_back(point);
    }
    vertical_acceleration_ = b.observable("az", "m/s^2", "vertical acceleration of the CG");
    if (horizontal_) {
      horizontal_acceleration_ = b.observable(
          "a" + axis, "m/s^2", fmt::format("acceleration of the CG along world {}", axis));
    }
    angular_acceleration_ =
        b.observable(plane + "_acc", "rad/s^2", roll ? "roll acceleration" : "pitch acceleration");
    energy_ = b.observable("energy", "J", "kinetic + potential energy");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const S& w = x.value(vertical_velocity_);
    const S& rate = x.value(rate_);
    const S horizontal_velocity = horizontal_ ? x.value(horizontal_velocity_) : S(0.0);
    const S turn = sign_ * x.value(angle_);
    const S cos_turn = cos(turn), sin_turn = sin(turn);
    const S spin = sign_ * rate;  // the rate from h towards z
    S vertical_force = S(0.0), horizontal_force = S(0.0), moment = S(0.0);
    for (const Point& point : points_) {
      const auto [r_h, r_z] = point.world_offset(cos_turn, sin_turn);
      const S f_z = point.vertical.impose(x, w + spin * r_h);
      vertical_force += f_z;
      moment += r_h * f_z;
      if (horizontal_) {
        const S f_h = point.horizontal.impose(x, horizontal_velocity - spin * r_z);
        horizontal_force += f_h;
        moment -= r_z * f_h;
      }
    }
    const S& dw = x.derivative(vertical_velocity_);
    const S& rate_derivative = x.derivative(rate_);
    x.set_residual(vertical_velocity_, mass_ * (dw + gravity_) - vertical_force);
    x.set_residual(rate_, inertia_ * rate_derivative - sign_ * moment);
    x.set_residual(angle_, x.derivative(angle_) - rate);
    x.set_residual(height_, x.derivative(height_) - w);
    if (horizontal_) {
      x.set_residual(horizontal_velocity_,
                     mass_ * x.derivative(horizontal_velocity_) - horizontal_force);
      x.set_residual(horizontal_position_,
                     x.derivative(horizontal_position_) - horizontal_velocity);
    }
    if (x.observing() || acceleration_outputs_) {
      const S spin_rate = sign_ * rate_derivative;
      for (const Point& point : points_) {
        const auto [r_h, r_z] = point.world_offset(cos_turn, sin_turn);
        point.acceleration.record(x, dw + spin_rate * r_h - spin * spin * r_z);
      }
    }
    if (x.observing()) {
      x.observe(vertical_acceleration_, dw);
      if (horizontal_) x.observe(horizontal_acceleration_, x.derivative(horizontal_velocity_));
      x.observe(angular_acceleration_, rate_derivative);
      const S kinetic = 0.5 * mass_ * (w * w + horizontal_velocity * horizontal_velocity) +
                        0.5 * inertia_ * rate * rate;
      x.observe(energy_, kinetic + mass_ * gravity_ * x.value(height_));
    }
  }

 private:
  struct Point {
    double along = 0.0, up = 0.0;  // body offsets from the CG: in-plane horizontal, z
    ImposedVelocityPort horizontal, vertical;
    AttachmentAcceleration acceleration;

    // (r_h, r_z): the offset in world axes, the body turned by a from h towards z.
    template <class S>
    std::array<S, 2> world_offset(const S& cos_turn, const S& sin_turn) const {
      return {along * cos_turn - up * sin_turn, along * sin_turn + up * cos_turn};
    }
  };

  double sign_ = 1.0, mass_ = 0.0, inertia_ = 0.0, gravity_ = 0.0;
  bool horizontal_ = false, acceleration_outputs_ = false;
  VarId vertical_velocity_, rate_, angle_, height_, horizontal_velocity_, horizontal_position_;
  std::vector<Point> points_;
  ObservableId vertical_acceleration_, horizontal_acceleration_, angular_acceleration_, energy_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::PlanarBody, "vehicle.planar_body")
