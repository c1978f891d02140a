// Modes from the linearization: the quarter car against its characteristic polynomial,
// the truck's bounce, pitch and roll against hand calculation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>

#include "solvers/linearize.hpp"
#include "tests/simulation_run.hpp"
#include "tests/truck_netlist.hpp"

namespace hpsim {
namespace {

std::vector<Mode> modes_of(const std::string& relative_path, const LoadOptions& options = {}) {
  const Model model = load_model(std::string(HPSIM_SOURCE_DIR) + "/" + relative_path, options);
  System system(model);
  std::vector<double> y, yp;
  start_state(system, model.settings, y, yp);
  std::vector<Mode> modes;
  for (Mode& mode : linear_modes(system, model.settings.t_start, y, yp)) {
    if (std::abs(mode.eigenvalue) > 1e-6) modes.push_back(std::move(mode));
  }
  return modes;
}

TEST(Linearize, QuarterCarEigenvaluesMatchTheCharacteristicPolynomial) {
  // M x'' + C x' + K x = 0 for (z_s, z_us), tyre damping on the hub velocity.
  const double ms = 2100, mus = 600, cs = 8000, cus = 6000, ks = 102600, kus = 180000;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4);
  a(0, 2) = 1.0;
  a(1, 3) = 1.0;
  a(2, 0) = -ks / ms, a(2, 1) = ks / ms, a(2, 2) = -cs / ms, a(2, 3) = cs / ms;
  a(3, 0) = ks / mus, a(3, 1) = -(ks + kus) / mus, a(3, 2) = cs / mus, a(3, 3) = -(cs + cus) / mus;
  const Eigen::VectorXcd exact = a.eigenvalues();
  const std::vector<Mode> modes = modes_of("models/quarter_car/linear.yaml");
  ASSERT_EQ(modes.size(), 2u);
  for (const Mode& mode : modes) {
    double nearest = INFINITY;
    for (Eigen::Index i = 0; i < exact.size(); ++i)
      nearest = std::min(nearest, std::abs(exact(i) - mode.eigenvalue));
    EXPECT_LT(nearest, 1e-8 * std::abs(mode.eigenvalue)) << mode.eigenvalue;
  }
}

double amplitude(const Mode& mode, const std::string& state) {
  for (const auto& [name, weight] : mode.participation) {
    if (name == state) return weight;
  }
  return 0.0;
}

// The share of `state` in the body's motion in `mode`, each body motion compared as a
// displacement at a corner: participation is relative to the state's nominal (Z 0.1 m,
// angles 0.01 rad) and angles act through a lever arm (3 m in pitch, the 1.08 m half
// track in roll).
double body_share(const Mode& mode, const std::string& state) {
  const std::vector<std::pair<std::string, double>> body_motions = {
      {"truck.body.Z", 0.1}, {"truck.body.pitch", 0.01 * 3.0}, {"truck.body.roll", 0.01 * 1.08}};
  double total = 0.0, own = 0.0;
  for (const auto& [name, scale] : body_motions) {
    total += scale * amplitude(mode, name);
    if (name == state) own = scale * amplitude(mode, name);
  }
  return total > 0.0 ? own / total : 0.0;
}

TEST(Linearize, TruckBouncePitchAndRollAgainstHandCalculation) {
  // The truck with linear dampers set to zero and no tyre slip stiffness, so that its
  // body modes are those of springs, tyres and bars alone. Hand calculation: the body on
  // each corner's spring in series with its tyre, wheel masses neglected; bounce and
  // pitch couple through the uneven axle layout (the 2 x 2 problem K v = w^2 M v over
  // (Z, pitch)); roll on the springs and the bars, each bar in series with its axle's
  // tyres in roll. The CG sits h = 0.6 m above the mounts. With the tyres taking no
  // horizontal force the wheels, which move with the mounts along x and y, and the body
  // turn about their common CG: the angular inertias gain h^2 m_s m_w / (m_s + m_w), and
  // gravity takes m_s g h off the angular stiffnesses.
  const std::string text = testing::truck_netlist(
      ", damper: linear, c_us: 0 N*s/m, road_kind: sine, speed: 1 m/s, "
      "longitudinal_stiffness: 1e-6 N, cornering_stiffness: 1e-6 N/rad",
      "simulation: {t_end: 1 s, start: settle}\n");
  LoadOptions options;
  testing::set_on_every_corner(options, "damper.damping", "0 N*s/m");
  testing::set_on_every_corner(options, "wheel.road.amplitude", "0 m");
  const Model model = load_model_from_string(text, "undamped.yaml", options);
  System system(model);
  std::vector<double> y, yp;
  start_state(system, model.settings, y, yp);
  const std::vector<Mode> modes = linear_modes(system, model.settings.t_start, y, yp);

  const double tyre = 400000.0, kf = 74000.0 * tyre / (74000.0 + tyre),
               kr = 82000.0 * tyre / (82000.0 + tyre);
  const double axle_x[4] = {2.90, 1.17, -1.82, -3.20};
  const double corner_k[4] = {kf, kf, kr, kr};
  Eigen::Matrix2d stiffness = Eigen::Matrix2d::Zero();
  for (int axle = 0; axle < 4; ++axle) {
    const Eigen::Vector2d shape(1.0, -axle_x[axle]);  // nose-up pitch lowers the front
    stiffness += 2.0 * corner_k[axle] * shape * shape.transpose();
  }
  const double body_mass = 16000.0, wheels_mass = 8 * 500.0, mount_depth = 0.6;
  const double gravity_moment = body_mass * 9.81 * mount_depth;
  const double carried_inertia =
      mount_depth * mount_depth * body_mass * wheels_mass / (body_mass + wheels_mass);
  stiffness(1, 1) -= gravity_moment;
  // The body's inertias as models/truck/parameters.yaml gives them.
  const Declaration& body =
      model.components[model.find_component("truck.body")].component->declaration();
  const auto inertia = [&](const char* name) {
    return body.parameter_values[body.find_parameter(name)].real;
  };
  const Eigen::Matrix2d mass =
      Eigen::Vector2d(body_mass, inertia("inertia_yy") + carried_inertia).asDiagonal();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> bounce_pitch(stiffness, mass);
  const double bounce = std::sqrt(bounce_pitch.eigenvalues()(0)) / (2 * std::numbers::pi);
  const double pitch = std::sqrt(bounce_pitch.eigenvalues()(1)) / (2 * std::numbers::pi);
  const double half_track = 1.08, bar = 80000.0, tyre_roll = 2 * tyre * half_track * half_track;
  const double roll_stiffness = 4 * (kf + kr) * half_track * half_track +
                                4 * bar * tyre_roll / (bar + tyre_roll) - gravity_moment;
  const double roll = std::sqrt(roll_stiffness / (inertia("inertia_xx") + carried_inertia)) /
                      (2 * std::numbers::pi);

  // Each hand value must be matched by a mode within the tolerance in which that body
  // motion is the larger part (bounce and pitch share their two modes).
  auto matched = [&](double frequency, const std::string& state, double tolerance) {
    for (const Mode& mode : modes) {
      if (std::fabs(mode.frequency - frequency) < tolerance * frequency &&
          body_share(mode, state) > 0.5)
        return true;
    }
    return false;
  };
  // The hand model leaves out the wheels' vertical motion, which takes part in all three.
  EXPECT_TRUE(matched(bounce, "truck.body.Z", 0.03)) << "bounce " << bounce << " Hz";
  EXPECT_TRUE(matched(pitch, "truck.body.pitch", 0.03)) << "pitch " << pitch << " Hz";
  EXPECT_TRUE(matched(roll, "truck.body.roll", 0.03)) << "roll " << roll << " Hz";
}

}  // namespace
}  // namespace hpsim
