// The planar rigid body: its heave-and-roll (pitch) modes on two springs against the 2-DOF
// closed form, energy on springs at large angles, the same motion as the 6-DOF body
// restricted to its plane, and its parameter errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "solvers/linearize.hpp"
#include "tests/load_errors.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

// The body on a spring to ground under each of its two attachments, at rest under its
// weight. OFFSETS is points_y (roll) or points_x (pitch).
constexpr const char* kOnTwoSprings = R"(
components:
  body: {type: vehicle.planar_body, plane: PLANE, mass: 1000 kg, inertia: 400 kg*m^2,
         OFFSETS: [1.2, -0.8], points_z: [-0.3, -0.3]}
  ground: {type: translational.ground}
  s1: {type: translational.spring, stiffness: 30000 N/m}
  s2: {type: translational.spring, stiffness: 50000 N/m}
connections:
  - [ground.p, s1.a, s2.a]
  - [s1.b, body.z1]
  - [s2.b, body.z2]
simulation: {t_end: 1 s, start: equilibrium}
)";

TEST(PlanarBody, HeaveAndRollOrPitchModesOnTwoSpringsMatchTheTwoDofClosedForm) {
  // Small motions about the rest state in (Z, a), a = +roll or -pitch the angle from the
  // in-plane horizontal axis h towards z. Attachment k at (h_k, z_k) rises by Z + h_k a; at
  // rest its spring carries F_k (F_1 + F_2 = m g, h_1 F_1 + h_2 F_2 = 0), and turned by a
  // its lever arm is h_k cos a - z_k sin a = h_k - z_k a, so the weight's moment adds
  // (z_1 F_1 + z_2 F_2) a = z m g a (z_1 = z_2 = z) to the angular stiffness:
  //   m Z'' = -(k1 + k2) Z - (k1 h1 + k2 h2) a
  //   I a'' = -(k1 h1 + k2 h2) Z - (k1 h1^2 + k2 h2^2 + z m g) a
  // and with K11, K12, K22 these coefficients,
  //   w^2 = (K11/m + K22/I)/2 +- sqrt((K11/m - K22/I)^2/4 + K12^2/(m I)).
  const double m = 1000.0, inertia = 400.0, k1 = 30000.0, k2 = 50000.0, h1 = 1.2, h2 = -0.8,
               z = -0.3;
  const double k11 = k1 + k2, k12 = k1 * h1 + k2 * h2,
               k22 = k1 * h1 * h1 + k2 * h2 * h2 + z * m * kStandardGravity;
  const double mean = 0.5 * (k11 / m + k22 / inertia);
  const double half_split =
      std::sqrt(std::pow(0.5 * (k11 / m - k22 / inertia), 2) + k12 * k12 / (m * inertia));
  const double expected[2] = {std::sqrt(mean - half_split), std::sqrt(mean + half_split)};
  for (const auto& [plane, offsets] : {std::pair{"roll", "points_y"}, {"pitch", "points_x"}}) {
    SCOPED_TRACE(plane);
    const std::string text = replaced(replaced(kOnTwoSprings, "PLANE", plane), "OFFSETS", offsets);
    const Model model = load_model_from_string(text, "two_springs.yaml");
    System system(model);
    std::vector<double> y, yp;
    start_state(system, model.settings, y, yp);
    std::vector<double> omegas;
    for (const Mode& mode : linear_modes(system, model.settings.t_start, y, yp)) {
      if (std::abs(mode.eigenvalue) < 1e-6) continue;  // the positions' integrators
      EXPECT_LT(std::fabs(mode.eigenvalue.real()), 1e-9 * std::abs(mode.eigenvalue));
      omegas.push_back(2.0 * std::numbers::pi * mode.frequency);
    }
    ASSERT_EQ(omegas.size(), 2u);
    std::sort(omegas.begin(), omegas.end());
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(omegas[i], expected[i], 1e-6 * expected[i]);
  }
}

TEST(PlanarBody, UndampedOnSpringsItConservesEnergyAtLargeAngles) {
  // Roll-plane body with its horizontal translation, on two vertical springs and one
  // horizontal, swinging through about +-0.5 rad: body energy (kinetic + m g Z) plus the
  // springs' stays constant to the integration error (rtol 1e-10).
  const auto run = testing::simulate_text(R"(
components:
  body: {type: vehicle.planar_body, plane: roll, mass: 1000 kg, inertia: 400 kg*m^2,
         horizontal: true, points_y: [1, -0.7], points_z: [-0.4, 0.2], w0: 0.5 m/s,
         rate0: 3 rad/s, angle0: 0.2 rad, horizontal_velocity0: 0.3 m/s}
  ground: {type: translational.ground}
  s1: {type: translational.spring, stiffness: 30000 N/m}
  s2: {type: translational.spring, stiffness: 50000 N/m}
  s3: {type: translational.spring, stiffness: 20000 N/m}
connections:
  - [ground.p, s1.a, s2.a, s3.a]
  - [s1.b, body.z1]
  - [s2.b, body.z2]
  - [s3.b, body.y1]
outputs: {body: body.energy, s1: s1.energy, s2: s2.energy, s3: s3.energy, roll: body.roll}
simulation: {t_end: 3 s, output_interval: 5 ms, rtol: 1e-10, atol: 1e-12}
)");
  const auto body = run.column("body"), s1 = run.column("s1"), s2 = run.column("s2"),
             s3 = run.column("s3"), roll = run.column("roll");
  double largest_roll = 0.0, largest_exchange = 0.0;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const double total = body[i] + s1[i] + s2[i] + s3[i];
    EXPECT_NEAR(total, body[0], 1e-7 * body[0]) << "row " << i;
    largest_roll = std::max(largest_roll, std::fabs(roll[i]));
    largest_exchange = std::max(largest_exchange, s1[i] + s2[i] + s3[i]);
  }
  EXPECT_GT(largest_roll, 0.4);                // large angles: cos, sin far from 1, a
  EXPECT_GT(largest_exchange, 0.5 * body[0]);  // and the springs take most of the energy
}

// The 6-DOF body at zero forward speed, its attachments in one plane and loaded along
// world vertical, stays in that plane: its roll (pitch) and heave are the planar body's.
TEST(PlanarBody, MovesAsTheSixDofBodyRestrictedToItsPlane) {
  struct Case {
    const char* planar;
    const char* rigid;
    const char* angle;
  };
  const Case cases[] = {{"plane: roll, inertia: 400 kg*m^2, points_y: [1.2, -0.8], rate0: 4 rad/s",
                         "inertia_xx: 400 kg*m^2, inertia_yy: 900 kg*m^2, inertia_zz: 1000 kg*m^2, "
                         "points_x: [0, 0], points_y: [1.2, -0.8], p0: 4 rad/s",
                         "roll"},
                        {"plane: pitch, inertia: 400 kg*m^2, points_x: [1.2, -0.8], rate0: 4 rad/s",
                         "inertia_xx: 900 kg*m^2, inertia_yy: 400 kg*m^2, inertia_zz: 1000 kg*m^2, "
                         "points_x: [1.2, -0.8], points_y: [0, 0], q0: 4 rad/s",
                         "pitch"}};
  const std::string model = R"(
components:
  body: {type: BODY, mass: 1000 kg, points_z: [-0.4, -0.4], w0: 0.3 m/s}
  ground: {type: translational.ground}
  s1: {type: translational.spring, stiffness: 30000 N/m}
  s2: {type: translational.spring, stiffness: 50000 N/m}
connections:
  - [ground.p, s1.a, s2.a]
  - [s1.b, body.z1]
  - [s2.b, body.z2]
outputs: {angle: body.ANGLE, Z: body.Z}
simulation: {t_end: 2 s, output_interval: 10 ms, rtol: 1e-10, atol: 1e-12}
)";
  for (const Case& c : cases) {
    SCOPED_TRACE(c.angle);
    const std::string with_angle = replaced(model, "ANGLE", c.angle);
    const auto planar = testing::simulate_text(
        replaced(with_angle, "BODY", std::string("vehicle.planar_body, ") + c.planar));
    const auto rigid = testing::simulate_text(replaced(
        with_angle, "BODY", std::string("vehicle.rigid_body, z_ports: world, ") + c.rigid));
    const auto angle = planar.column("angle"), rigid_angle = rigid.column("angle");
    const auto height = planar.column("Z"), rigid_height = rigid.column("Z");
    ASSERT_EQ(angle.size(), rigid_angle.size());
    double largest = 0.0;
    for (std::size_t i = 0; i < angle.size(); ++i) {
      EXPECT_NEAR(angle[i], rigid_angle[i], 1e-7) << "row " << i;
      EXPECT_NEAR(height[i], rigid_height[i], 1e-8) << "row " << i;
      largest = std::max(largest, std::fabs(angle[i]));
    }
    EXPECT_GT(largest, 0.3);  // a large angle: the rotation is exact in both
  }
}

TEST(PlanarBody, ParameterErrorsNameTheParameterAndWhatIsExpected) {
  testing::expect_load_error(R"(components:
  body: {type: vehicle.planar_body, plane: yaw, mass: 1 kg, inertia: 1 kg*m^2,
         points_y: [1], points_z: [0]}
)",
                             "net.yaml:2:44",
                             {"component 'body'", "parameter 'plane'",
                              "'yaw' is not one of: "
                              "roll, pitch"});
  testing::expect_load_error(
      R"(components:
  body: {type: vehicle.planar_body, plane: roll, mass: 1 kg, inertia: 1 kg*m^2,
         points_x: [1], points_z: [0]}
)",
      "net.yaml:3:20",
      {"parameter 'points_x'", "roll-plane body", "points_y and points_z", "plane: pitch"});
  testing::expect_load_error(R"(components:
  body: {type: vehicle.planar_body, plane: pitch, mass: 1 kg, inertia: 1 kg*m^2,
         points_x: [1, -1], points_z: [0]}
)",
                             "net.yaml:3:20",
                             {"parameter 'points_x'", "as many entries as points_z (1)"});
}

}  // namespace
}  // namespace hpsim
