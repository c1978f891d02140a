// The 22-DOF truck: statics, symmetry, steering; the tyre's lift-off.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/simulation_run.hpp"
#include "tests/truck_netlist.hpp"

namespace hpsim {
namespace {

// The truck subsystem with every output, for a short run.
std::string truck_model(const std::string& instance_parameters, const std::string& t_end) {
  std::string outputs = "outputs:\n";
  for (const char* name : {"body_ay", "roll", "roll_acc", "yaw_acc", "yaw_rate", "speed"}) {
    outputs += fmt::format("  {0}: truck.{0}\n", name);
  }
  for (int k = 1; k <= 8; ++k)
    outputs += fmt::format("  tyre_force_{0}: truck.tyre_force_{0}\n", k);
  return testing::truck_netlist(instance_parameters,
                                outputs + "simulation: {t_end: " + t_end +
                                    ", output_interval: 10 ms, rtol: 1e-6, start: settle}\n");
}

TEST(Truck, StaticWheelLoadsCarryTheWeightAndBalanceThePitch) {
  const auto run =
      testing::simulate_text(truck_model(", road_kind: sine, speed: 20 m/s", "0.05 s"));
  // The sine road starts at zero height: at t0 the truck rests on level ground.
  const double axle_x[4] = {2.90, 1.17, -1.82, -3.20};
  double total = 0.0, moment = 0.0;
  for (int k = 1; k <= 8; ++k) {
    const double load = run.column(fmt::format("tyre_force_{}", k)).front();
    EXPECT_GT(load, 10e3) << "wheel " << k;
    total += load;
    moment += load * axle_x[(k - 1) / 2];
  }
  const double weight = (16000.0 + 8 * 500.0) * 9.80665;
  EXPECT_NEAR(total, weight, 1e-3 * weight);
  // Pitch balance about the CG: the loads' moment is that of the unsprung weights, plus
  // the rolling resistance (0.6 % of the load) acting at the 0.6 m mount height, about
  // 8 x 150 N x 0.6 m; a load distribution off by 1 % of the weight would miss by ~6 kN m.
  double unsprung_moment = 0.0;
  for (double x : axle_x) unsprung_moment += 2 * 500.0 * 9.80665 * x;
  EXPECT_NEAR(moment, unsprung_moment, 8 * 0.006 * 25e3 * 0.6 * 1.2);
}

TEST(Truck, StraightDrivingOnASymmetricRoadStaysInTheVerticalPlane) {
  const auto run = testing::simulate_text(truck_model(", right_track_seed_offset: 0", "2 s"));
  for (const char* lateral : {"body_ay", "roll_acc", "yaw_acc"}) {
    const auto values = run.column(lateral);
    EXPECT_LT(*std::max_element(values.begin(), values.end(),
                                [](double a, double b) { return std::fabs(a) < std::fabs(b); }),
              1e-6)
        << lateral;
  }
}

TEST(Truck, AStepSteerToTheLeftYawsToTheLeft) {
  const auto run = testing::simulate_text(
      truck_model(", right_track_seed_offset: 0, steer_angle: 0.02 rad, steer_time: 0.5 s", "2 s"));
  const auto yaw_rate = run.column("yaw_rate");
  EXPECT_NEAR(yaw_rate[40], 0.0, 1e-6);  // before the step (t = 0.4 s)
  EXPECT_GT(yaw_rate.back(), 0.01);      // z up: a left turn has a positive yaw rate
}

double rms(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / static_cast<double>(values.size()));
}

TEST(Truck, CoherentWheelTracksRollItLess) {
  // On the filtered-noise road a coherent right track is z_own + H (z_left - z_own),
  // H = b / (s + b): the left-right difference, what rolls the truck, is s / (s + b) of the
  // independent tracks' at every frequency, most reduced for the long waves.
  const auto independent = testing::simulate_text(truck_model("", "5 s"));
  const auto coherent = testing::simulate_text(truck_model(", road_coherence: isotropic", "5 s"));
  EXPECT_LT(rms(coherent.column("roll")), 0.5 * rms(independent.column("roll")));
  EXPECT_LT(rms(coherent.column("roll_acc")), rms(independent.column("roll_acc")));
}

// The contact switches of a wheel bouncing on a sine road z_r = 0.1 m sin(8 pi t), by fine
// fixed steps of m x'' = -m g + F, F = k d - c v while d > 0 and k d - c v > 0 (else 0),
// d = d0 + z_r - x, v = x' - z_r' (relative damping) or x' (hub). At rest at t = 0:
// k d0 = m g + c v(0). Under the relative law the road's rate at t = 0 is 2.5 m/s, and
// c z_r'(0) exceeds the weight: the wheel starts in the air (d0 < 0) and lands at once.
std::vector<double> reference_contact_switches(double t_end, bool relative) {
  const double m = 100.0, k = 200e3, c = 500.0, g = 9.80665, dt = 1e-6;
  const double omega = 8.0 * M_PI;
  const auto road_rate = [&](double t) {
    return relative ? 0.1 * omega * std::cos(omega * t) : 0.0;
  };
  const double d0 = (m * g - c * road_rate(0.0)) / k;
  double x = 0.0, v = 0.0;
  bool in_contact = d0 > 0.0;
  std::vector<double> switches;
  for (long i = 0; i * dt <= t_end; ++i) {
    const double t = i * dt;
    const double d = d0 + 0.1 * std::sin(omega * t) - x;
    const double load = k * d - c * (v - road_rate(t));
    const bool pushing = d > 0.0 && load > 0.0;
    if (pushing != in_contact) switches.push_back(t);
    in_contact = pushing;
    v += (-g + (pushing ? load / m : 0.0)) * dt;
    x += v * dt;
  }
  return switches;
}

TEST(Tyre, LiftsOffAndTouchesDownWhenAFineStepReferenceDoes) {
  // The road's acceleration amplitude (0.1 m (8 pi/s)^2 = 63 m/s^2) far exceeds g: the
  // wheel is thrown off, flies for most of a second, lands and is thrown off again.
  for (const bool relative : {true, false}) {
    const auto run = testing::simulate_text(fmt::format(R"(
components:
  road: {{type: vehicle.road, kind: sine, amplitude: 0.1 m, frequency: 4 Hz}}
  tyre: {{type: vehicle.tyre_vertical, stiffness: 200 kN/m, damping: 500 N*s/m, damping_on: {}}}
  wheel: {{type: translational.mass, mass: 100 kg, gravity: true}}
connections:
  - [road.y, tyre.road]
  - [road.dy, tyre.road_rate]
  - [tyre.hub, wheel.p]
outputs: {{force: tyre.force}}
simulation: {{t_end: 2 s, output_interval: 1 ms, start: equilibrium}}
)",
                                                        relative ? "relative" : "hub"));
    const auto force = run.column("force");
    std::vector<double> switches;
    for (std::size_t i = 1; i < force.size(); ++i) {
      if ((force[i] > 0.0) != (force[i - 1] > 0.0)) switches.push_back(run.recorder.times[i]);
    }
    const std::vector<double> expected = reference_contact_switches(2.0, relative);
    ASSERT_EQ(switches.size(), expected.size()) << relative;  // lift-off, touch-down, ...
    ASSERT_GE(expected.size(), 3u);
    // Each switch shows on the first 1 ms output row after it.
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_NEAR(switches[i], expected[i], 1e-3) << relative;
    }
    EXPECT_GT(*std::max_element(force.begin(), force.end()), 2 * 100 * 9.80665);  // it landed
    for (double f : force) EXPECT_GE(f, 0.0);  // never pulling on the road
  }
}

}  // namespace
}  // namespace hpsim

namespace hpsim {
namespace {

TEST(Truck, DriveTorqueOnTheRearAxlesAcceleratesIt) {
  // Flat road, torque T on each of the four rear wheels: once the slips have built up,
  // a = (4 T / R - f_r W) / (m_s + 8 m_w + 8 J / R^2), the wheels' spin inertia counting
  // through R. Coasting (T = 0), rolling resistance alone slows it down.
  auto mean_acceleration = [](const std::string& torque) {
    LoadOptions options;
    testing::set_on_every_corner(options, "wheel.road.amplitude", "0 m");
    const auto run = testing::simulate_model(load_model_from_string(
        truck_model(", road_kind: sine, speed: 20 m/s, drive_torque: " + torque, "4 s"),
        "drive.yaml", options));
    const auto& times = run.recorder.times;
    const auto speed = run.column("speed");
    const std::size_t from = std::lower_bound(times.begin(), times.end(), 1.0) - times.begin();
    return (speed.back() - speed[from]) / (times.back() - times[from]);
  };
  const double radius = 0.499, weight = 20000.0 * 9.80665, rolling = 0.006 * weight;
  const double inertia = 20000.0 + 8 * 20.0 / (radius * radius);
  EXPECT_NEAR(mean_acceleration("2000 N*m"), (4 * 2000.0 / radius - rolling) / inertia,
              0.01 * (4 * 2000.0 / radius) / inertia);
  EXPECT_NEAR(mean_acceleration("0 N*m"), -rolling / inertia, 0.01 * rolling / inertia);
}

TEST(Truck, WithoutDampingItConservesEnergy) {
  // Linear dampers set to zero, no tyre damping, rolling resistance or slip stiffness,
  // a flat road: the truck dropped onto its tyres (start: given) swings without losing
  // energy. Every storage element reports an `energy` observable; their sum is constant.
  // At 20 m/s, so that the pitching body's world-vertical mounts and body-axis forward
  // motion must exchange energy exactly.
  const std::string text = testing::truck_netlist(
      ", damper: linear, c_us: 0 N*s/m, road_kind: sine, speed: 20 m/s, "
      "longitudinal_stiffness: 1e-6 N, cornering_stiffness: 1e-6 N/rad",
      "simulation: {t_end: 2 s, output_interval: 5 ms, rtol: 1e-9, atol: 1e-9}\n");
  LoadOptions options;
  testing::set_on_every_corner(options, "damper.damping", "0 N*s/m");
  testing::set_on_every_corner(options, "wheel.tyre.rolling_resistance", "0");
  testing::set_on_every_corner(options, "wheel.road.amplitude", "0 m");
  const auto run = testing::simulate_model(load_model_from_string(text, "energy.yaml", options));
  std::vector<int> energies;
  for (std::size_t i = 0; i < run.model.outputs.size(); ++i) {
    if (run.model.outputs[i].name.ends_with(".energy")) energies.push_back(static_cast<int>(i));
  }
  ASSERT_GE(energies.size(), 8u * 4u + 2u);  // springs, tyres, masses, spins, bars, body
  std::vector<double> total;
  for (const auto& row : run.recorder.rows) {
    double sum = 0.0;
    for (int i : energies) sum += row[i];
    total.push_back(sum);
  }
  const int body_energy = run.output("truck.body.energy");
  double exchanged = 0.0;
  for (const auto& row : run.recorder.rows) {
    exchanged =
        std::max(exchanged, std::fabs(row[body_energy] - run.recorder.rows[0][body_energy]));
  }
  EXPECT_GT(exchanged, 1e3);  // it did swing: kJ moved between the body and the springs
  for (double value : total) EXPECT_NEAR(value, total.front(), 1e-5 * exchanged);
}

}  // namespace
}  // namespace hpsim
