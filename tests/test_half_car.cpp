// The roll-plane half car of models/half_car/: no unsupported mode (which the 6-DOF body
// on the same two supports has), and what cross-connecting its two proposed HPDs does
// over a one-sided bump.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "solvers/linearize.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

const std::string kHalfCarFolder = std::string(HPSIM_SOURCE_DIR) + "/models/half_car/";

// Every eigenvalue of the model's linearization about its start state, but the zero
// ones of its integrators (positions, fluid inventories).
std::vector<std::complex<double>> eigenvalues(const Model& model) {
  System system(model);
  std::vector<double> y, yp;
  start_state(system, model.settings, y, yp);
  std::vector<std::complex<double>> values;
  for (const Mode& mode : linear_modes(system, model.settings.t_start, y, yp)) {
    if (std::abs(mode.eigenvalue) > 1e-6) values.push_back(mode.eigenvalue);
  }
  return values;
}

double real_parameter(const Model& model, const std::string& component, const char* name) {
  const Declaration& declaration =
      model.components[model.find_component(component)].component->declaration();
  return declaration.parameter_values[declaration.find_parameter(name)].real;
}

// half_car.yaml as a model of its own, its planar body replaced by vehicle.rigid_body on
// the same two mounts (in the plane x = 0), started by a settle: with 6 DOF on two
// supports the static solve has more balances than deflections.
Model six_dof_half_car() {
  std::ifstream file(kHalfCarFolder + "half_car.yaml");
  std::stringstream text;
  text << file.rdbuf();
  std::string netlist = text.str();
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = netlist.find(from);
    EXPECT_NE(at, std::string::npos) << "half_car.yaml has no '" << from << "'";
    if (at != std::string::npos) netlist.replace(at, from.size(), to);
  };
  replace("subsystem: half_car\n", "model: half_car_six_dof\n");
  replace("type: vehicle.planar_body, plane: roll, mass: $m_axle, inertia: $inertia_roll,",
          "type: vehicle.rigid_body, mass: $m_axle, inertia_xx: $inertia_roll, z_ports: world, "
          "inertia_yy: $inertia_yy / 4, inertia_zz: $inertia_zz / 4, points_x: [0, 0],");
  netlist += "simulation: {t_end: 1 s, start: settle}\n";
  return load_model_from_string(netlist, kHalfCarFolder + "half_car_six_dof.yaml");
}

TEST(HalfCar, HasNoUnsupportedModeWhereTheSixDofBodyHasItsPitch) {
  // The planar body has no pitch to lose: every mode of the half car decays, cross-
  // connected or not.
  std::vector<std::complex<double>> planar;
  for (const char* file : {"standalone.yaml", "cross_connected.yaml"}) {
    SCOPED_TRACE(file);
    const std::vector<std::complex<double>> values = eigenvalues(load_model(kHalfCarFolder + file));
    ASSERT_GE(values.size(), 6u);
    for (const auto& value : values) EXPECT_LT(value.real(), 0.0) << value;
    if (planar.empty()) planar = values;
  }
  // The 6-DOF body on the same supports: its pitch is held by nothing, and the weight,
  // h = 0.6 m above the mounts, tips it over as an inverted pendulum,
  // I_yy theta'' = m g h theta, lambda = +sqrt(m g h / I_yy). Everything else moves in
  // the roll plane exactly as the planar body does: the same modes.
  const Model six_dof = six_dof_half_car();
  const double mass = real_parameter(six_dof, "body", "mass");
  const double pitch_inertia = real_parameter(six_dof, "body", "inertia_yy");
  const double unstable = std::sqrt(mass * kStandardGravity * 0.6 / pitch_inertia);
  const std::vector<std::complex<double>> values = eigenvalues(six_dof);
  const auto nearest = [&](std::complex<double> target) {
    double distance = INFINITY;
    for (const auto& value : values) distance = std::min(distance, std::abs(value - target));
    return distance;
  };
  EXPECT_LT(nearest(unstable), 1e-6 * unstable) << "lambda = " << unstable << " 1/s";
  for (const auto& value : values) {
    if (std::abs(value - unstable) > 1e-3) {
      EXPECT_LT(value.real(), 0.0) << value;
    }
  }
  for (const auto& value : planar) EXPECT_LT(nearest(value), 1e-6 * std::abs(value)) << value;
}

double peak(const std::vector<double>& values) {
  double largest = 0.0;
  for (double value : values) largest = std::max(largest, std::fabs(value));
  return largest;
}

TEST(HalfCar, CrossConnectingTheDampersCutsTheBumpsPeakForcesButNotItsRoll) {
  // A 50 mm bump under the left wheel only is half bounce and half roll. In bounce the
  // links pass fluid (one end of each is compressed while the other expands), in roll
  // little (both ends of a link are compressed or expanded together:
  // link_orifices.yaml). So the cross-connected car rolls as far as the standalone one,
  // but at the bump the left compression chamber's pressure spike escapes through in2
  // into the right rebound chamber (q_in2 > 0), which pulls the right side down: the
  // bumped damper pushes less (the peak heave acceleration falls by a third), the
  // right one pulls, so the peak roll moment falls less than the heave force (roll
  // acceleration 14 % lower), and the right damper, on a flat track, is dragged through
  // more than twice the stroke.
  LoadOptions options;
  options.t_end = 1.0;  // the bump is crossed at 0.25 s; the peaks are over by 0.5 s
  const auto standalone = testing::simulate_file("models/half_car/standalone.yaml", options);
  const auto linked = testing::simulate_file("models/half_car/cross_connected.yaml", options);
  const auto ratio = [&](const std::string& output) {
    return peak(linked.column(output)) / peak(standalone.column(output));
  };
  for (const auto* run : {&standalone, &linked}) {
    const auto roll = run->column("roll");
    const auto top = std::max_element(roll.begin(), roll.end());
    EXPECT_GT(*top, 4e-3);  // the left side rises: positive roll, 4.4 mrad
    EXPECT_GT(*top, -*std::min_element(roll.begin(), roll.end()));
  }
  EXPECT_NEAR(ratio("roll"), 1.0, 0.03);  // measured 1.008
  EXPECT_LT(ratio("body_az"), 0.75);      // 0.685
  EXPECT_LT(ratio("heave"), 0.9);         // 0.811
  EXPECT_LT(ratio("roll_acc"), 0.92);     // 0.863
  EXPECT_GT(ratio("defl_right"), 2.0);    // 2.61
  const auto roll_acc = linked.column("roll_acc"), q_in2 = linked.column("q_in2");
  const auto at_peak = std::max_element(roll_acc.begin(), roll_acc.end()) - roll_acc.begin();
  EXPECT_GT(q_in2[at_peak], 0.0) << "left compression to right rebound at the bump";
}

}  // namespace
}  // namespace hpsim
