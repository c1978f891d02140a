// The 6-DOF rigid body: free fall, torque-free tumbling, heave and pitch on springs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

using testing::simulate_text;

TEST(RigidBody, FallsFreelyUnderGravity) {
  const auto run = simulate_text(R"(
components:
  body: {type: vehicle.rigid_body, mass: 1000 kg, inertia_xx: 100 kg*m^2, inertia_yy: 200 kg*m^2,
         inertia_zz: 250 kg*m^2, points_x: [0], points_y: [0], points_z: [0], u0: 3 m/s}
outputs: {X: body.X, Z: body.Z, az: body.az}
simulation: {t_end: 2 s, output_interval: 0.1 s, rtol: 1e-9, atol: 1e-10}
)");
  for (std::size_t i = 0; i < run.recorder.times.size(); ++i) {
    const double t = run.recorder.times[i];
    EXPECT_NEAR(run.recorder.rows[i][0], 3.0 * t, 1e-6);
    EXPECT_NEAR(run.recorder.rows[i][1], -0.5 * 9.80665 * t * t, 1e-6);
    EXPECT_NEAR(run.recorder.rows[i][2], -9.80665, 1e-6);
  }
}

TEST(RigidBody, VerticalPortsFollowWorldVerticalOrTheBodyAxis) {
  // No gravity, 10 m/s forward, pitching at a steady 0.5 rad/s about a principal axis:
  // the world velocity stays (10, 0, 0), so a point at the CG moves vertically at 0 in
  // the world, while along the body's z axis (pitch theta = 0.5 t, nose down for q > 0
  // in ISO axes) its velocity is 10 sin(theta).
  const std::string model = R"(
components:
  body: {type: vehicle.rigid_body, mass: 1000 kg, inertia_xx: 100 kg*m^2, inertia_yy: 200 kg*m^2,
         inertia_zz: 250 kg*m^2, points_x: [0], points_y: [0], points_z: [0], u0: 10 m/s,
         q0: 0.5 rad/s, gravity: false, z_ports: PORTS}
outputs: {vz: body.z1, pitch: body.pitch, Z: body.Z}
simulation: {t_end: 2 s, output_interval: 0.1 s, rtol: 1e-9, atol: 1e-10}
)";
  const auto with_ports = [&](const std::string& ports) {
    std::string text = model;
    text.replace(text.find("PORTS"), 5, ports);
    return simulate_text(text);
  };
  const auto world = with_ports("world");
  const auto body = with_ports("body");
  for (std::size_t i = 0; i < world.recorder.times.size(); ++i) {
    const double theta = 0.5 * world.recorder.times[i];
    EXPECT_NEAR(world.recorder.rows[i][1], theta, 1e-6);
    EXPECT_NEAR(world.recorder.rows[i][0], 0.0, 1e-6);
    EXPECT_NEAR(world.recorder.rows[i][2], 0.0, 1e-6);
    EXPECT_NEAR(body.recorder.rows[i][0], 10.0 * std::sin(theta), 1e-5);
  }
}

TEST(RigidBody, TumblingAboutTheIntermediateAxisConservesEnergyAndMomentum) {
  // A spin about the intermediate principal axis is unstable: the body tumbles, which
  // exercises every omega x (I omega) term. Energy and |L| stay constant.
  const auto run = simulate_text(R"(
components:
  body: {type: vehicle.rigid_body, mass: 100 kg, inertia_xx: 10 kg*m^2, inertia_yy: 20 kg*m^2,
         inertia_zz: 30 kg*m^2, gravity: false, points_x: [0], points_y: [0], points_z: [0],
         p0: 0.01 rad/s, q0: 2 rad/s, r0: 0.01 rad/s}
outputs: {p: body.p, q: body.q, r: body.r, energy: body.energy}
simulation: {t_end: 20 s, output_interval: 10 ms, rtol: 1e-10, atol: 1e-12}
)");
  const auto p = run.column("p"), q = run.column("q"), r = run.column("r"),
             energy = run.column("energy");
  auto momentum = [&](std::size_t i) { return std::hypot(10 * p[i], 20 * q[i], 30 * r[i]); };
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(energy[i], energy[0], 1e-7 * energy[0]);
    EXPECT_NEAR(momentum(i), momentum(0), 1e-7 * momentum(0));
  }
  EXPECT_LT(*std::min_element(q.begin(), q.end()), -1.9);  // it did flip over
}

// A body on four springs to ground (no gravity): heave, pitch and roll frequencies.
constexpr const char* kOnSprings = R"(
components:
  body: {type: vehicle.rigid_body, mass: 1000 kg, inertia_xx: 200 kg*m^2, inertia_yy: 500 kg*m^2,
         inertia_zz: 600 kg*m^2, gravity: false, points_x: [1, 1, -1, -1],
         points_y: [0.5, -0.5, 0.5, -0.5], points_z: [0, 0, 0, 0], START}
  ground: {type: translational.ground}
  s1: {type: translational.spring, stiffness: 10000 N/m}
  s2: {type: translational.spring, stiffness: 10000 N/m}
  s3: {type: translational.spring, stiffness: 10000 N/m}
  s4: {type: translational.spring, stiffness: 10000 N/m}
connections:
  - [ground.p, s1.a, s2.a, s3.a, s4.a]
  - [s1.b, body.z1]
  - [s2.b, body.z2]
  - [s3.b, body.z3]
  - [s4.b, body.z4]
outputs: {Z: body.Z, pitch: body.pitch, roll: body.roll}
simulation: {t_end: 3 s, output_interval: 5 ms, rtol: 1e-9, atol: 1e-11}
)";

std::vector<double> free_response(const std::string& start, const std::string& output) {
  std::string text = kOnSprings;
  text.replace(text.find("START"), 5, start);
  return simulate_text(text).column(output);
}

TEST(RigidBody, HeavePitchAndRollFrequenciesOnSprings) {
  struct Mode {
    const char* start;
    const char* output;
    double rate, omega, sign;
  };
  // Heave sqrt(4k/m); pitch sqrt(4 k x^2 / Iyy); roll sqrt(4 k y^2 / Ixx). Pitch is
  // nose-down for a positive q with z up and x forward: theta = +q0/w sin(w t).
  const Mode modes[] = {{"w0: 0.1 m/s", "Z", 0.1, std::sqrt(40.0), 1.0},
                        {"q0: 0.1 rad/s", "pitch", 0.1, std::sqrt(40000.0 / 500.0), 1.0},
                        {"p0: 0.1 rad/s", "roll", 0.1, std::sqrt(10000.0 / 200.0), 1.0}};
  for (const Mode& mode : modes) {
    const std::vector<double> response = free_response(mode.start, mode.output);
    for (std::size_t i = 0; i < response.size(); ++i) {
      const double t = 0.005 * static_cast<double>(i);
      const double expected = mode.sign * mode.rate / mode.omega * std::sin(mode.omega * t);
      EXPECT_NEAR(response[i], expected, 2e-3 * mode.rate / mode.omega)
          << mode.output << " t = " << t;
    }
  }
}

}  // namespace
}  // namespace hpsim

namespace hpsim {
namespace {

TEST(RigidBody, SettlesOnItsSpringsWhereTheStaticSolveIsIndeterminate) {
  // Four supports for three equilibrium equations: `start: settle` lets the body sink
  // onto its springs in a damped run at frozen time. It then rests at Z = -m g / (4 k)
  // with the load shared by the symmetric springs.
  std::string text = kOnSprings;
  text.replace(text.find("gravity: false"), std::string("gravity: false").size(), "gravity: true");
  text.replace(text.find("START"), 5, "u0: 0 m/s");
  text.replace(text.find("rtol: 1e-9, atol: 1e-11}"),
               std::string("rtol: 1e-9, atol: 1e-11}").size(),
               "rtol: 1e-9, atol: 1e-11, start: settle}");
  const auto run = testing::simulate_text(text);
  const double rest = -1000.0 * 9.80665 / 40000.0;
  for (const auto& row : run.recorder.rows) {
    EXPECT_NEAR(row[0], rest, 1e-6);  // Z stays at rest
    EXPECT_NEAR(row[1], 0.0, 1e-9);   // no pitch
  }
}

}  // namespace
}  // namespace hpsim

namespace hpsim {
namespace {

TEST(RigidBody, AttachmentAccelerationIsTheRateOfItsPortVelocity) {
  // Heave, pitch and roll at once, with z_ports: world; az2 (observable) and a2 (signal
  // output) against the central difference of the velocity the body imposes at z2.
  const auto run = testing::simulate_text(R"(
components:
  body: {type: vehicle.rigid_body, mass: 1000 kg, inertia_xx: 200 kg*m^2, inertia_yy: 500 kg*m^2,
         inertia_zz: 600 kg*m^2, gravity: false, points_x: [1, 1.2, -1, -1],
         points_y: [0.5, -0.5, 0.5, -0.5], points_z: [0, -0.3, 0, 0], w0: 0.2 m/s, p0: 0.3 rad/s,
         q0: -0.2 rad/s, r0: 0.1 rad/s, z_ports: world, acceleration_outputs: true}
  ground: {type: translational.ground}
  s1: {type: translational.spring, stiffness: 10000 N/m}
  s2: {type: translational.spring, stiffness: 20000 N/m}
  s3: {type: translational.spring, stiffness: 10000 N/m}
  s4: {type: translational.spring, stiffness: 15000 N/m}
connections:
  - [ground.p, s1.a, s2.a, s3.a, s4.a]
  - [s1.b, body.z1]
  - [s2.b, body.z2]
  - [s3.b, body.z3]
  - [s4.b, body.z4]
outputs: {v2: body.z2, az2: body.az2, a2: body.a2}
simulation: {t_end: 1 s, output_interval: 1 ms, rtol: 1e-10, atol: 1e-12}
)");
  const auto v = run.column("v2"), az = run.column("az2"), signal = run.column("a2");
  double largest = 0.0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const double rate = (v[i + 1] - v[i - 1]) / 2e-3;
    EXPECT_NEAR(az[i], rate, 2e-3 * 5.0) << "row " << i;  // O(h^2) difference error
    EXPECT_NEAR(signal[i], az[i], 1e-6);  // a solved unknown against interpolated rates
    largest = std::max(largest, std::fabs(az[i]));
  }
  EXPECT_GT(largest, 1.0);  // the motion is large enough to test the terms
}

}  // namespace
}  // namespace hpsim
