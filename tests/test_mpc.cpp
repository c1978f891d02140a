// The MPC component: its first move against the closed-form minimizer, a closed loop on
// the very plant its model describes reaching the set-point, and its command bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "framework/state_space.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

// T y' + y = k u, T = 1/(2 pi f_c), as the signal.low_pass of the netlists below, and
// its zero-order-hold model at `period`: exact at the hits for a held command.
std::string write_first_order_plant(double cutoff, double gain, double period) {
  const double time_constant = 1.0 / (2.0 * std::numbers::pi * cutoff);
  StateSpaceModel continuous;
  continuous.A = Eigen::MatrixXd::Constant(1, 1, -1.0 / time_constant);
  continuous.B = Eigen::MatrixXd::Constant(1, 1, gain / time_constant);
  continuous.C = Eigen::MatrixXd::Identity(1, 1);
  continuous.D = Eigen::MatrixXd::Zero(1, 1);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("hpsim_mpc_plant_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  write_state_space(discretize(continuous, period), path);
  return path;
}

std::string loop_netlist(const std::string& plant, const std::string& settings) {
  return R"(
components:
  controller: {type: control.mpc, period: 0.05 s, plant: )" +
         plant + ", " + settings + R"(}
  plant: {type: signal.low_pass, cutoff: 0.5 Hz, gain: 2}
connections:
  - [controller.u, plant.u]
  - [plant.y, controller.y]
outputs: {y: plant.y, u: controller.u}
simulation: {t_end: 4 s, output_interval: 0.05 s, rtol: 1e-10, atol: 1e-12}
)";
}

TEST(Mpc, FirstMoveIsTheClosedFormMinimizer) {
  // P = M = 1 from rest: y(1) = h (u0 + du) with h = C B, so
  // J = q (h du - R)^2 + r du^2 is least at du = q h R / (q h^2 + r).
  const std::string plant = write_first_order_plant(0.5, 2.0, 0.05);
  const auto run = testing::simulate_text(loop_netlist(
      plant,
      "prediction_horizon: 1, control_horizon: 1, q: 2, r: 0.5, setpoint: 1, u_min: -100, "
      "u_max: 100"));
  const StateSpaceModel model = read_state_space(plant);
  const double h = model.C(0, 0) * model.B(0, 0);
  EXPECT_NEAR(run.column("u")[0], 2.0 * h * 1.0 / (2.0 * h * h + 0.5), 1e-12);
  std::filesystem::remove(plant);
}

TEST(Mpc, ClosedLoopOnItsOwnModelReachesTheSetPoint) {
  // The move penalty vanishes at rest, so the loop settles with no offset: y = R, u = R/k.
  const std::string plant = write_first_order_plant(0.5, 2.0, 0.05);
  const auto run = testing::simulate_text(
      loop_netlist(plant,
                   "prediction_horizon: 20, control_horizon: 3, r: 0.01, setpoint: 1, "
                   "u_min: -5, u_max: 5"));
  EXPECT_NEAR(run.column("y").back(), 1.0, 1e-6);
  EXPECT_NEAR(run.column("u").back(), 0.5, 1e-6);
  std::filesystem::remove(plant);
}

TEST(Mpc, CommandStaysWithinItsBoundsAndMovesAtMostDuMax) {
  // A set-point out of reach: u rises by du_max per sample to u_max and stays there,
  // and y settles at k u_max.
  const std::string plant = write_first_order_plant(0.5, 2.0, 0.05);
  const auto run = testing::simulate_text(
      loop_netlist(plant,
                   "prediction_horizon: 10, control_horizon: 3, r: 0.01, setpoint: 10, u_min: -2, "
                   "u_max: 2, du_max: 0.5"));
  const std::vector<double> u = run.column("u");
  for (std::size_t k = 0; k < u.size(); ++k) {
    EXPECT_LE(u[k], 2.0 + 1e-9);
    if (k > 0) {
      EXPECT_LE(u[k] - u[k - 1], 0.5 + 1e-9) << k;
    }
  }
  EXPECT_NEAR(u[0], 0.5, 1e-9);
  EXPECT_NEAR(u.back(), 2.0, 1e-9);
  EXPECT_NEAR(run.column("y").back(), 4.0, 1e-3);
  std::filesystem::remove(plant);
}

TEST(Mpc, ForceBandOfEquation55HoldsThePredictedForce) {
  // The model's second output is the "force" F = y, the band F_min |v| <= sgn(v) F <=
  // F_max |v| with v = 1 and F_max = 0.3 caps y at 0.3 although the set-point asks for 1.
  std::string plant = write_first_order_plant(0.5, 2.0, 0.05);
  StateSpaceModel model = read_state_space(plant);
  model.C = Eigen::MatrixXd{{model.C(0, 0)}, {model.C(0, 0)}};
  model.D = Eigen::MatrixXd::Zero(2, 1);
  model.K = Eigen::MatrixXd::Zero(1, 2);
  write_state_space(model, plant);
  std::string text =
      loop_netlist(plant,
                   "prediction_horizon: 10, control_horizon: 3, r: 0.01, setpoint: 1, u_min: -5, "
                   "u_max: 5, force_output: 2, force_min: 0 N*s/m, force_max: 0.3 N*s/m");
  text.replace(
      text.find("connections:"), 12,
      "  rate: {type: signal.constant, value: 1}\nconnections:\n  - [rate.y, controller.v]");
  const auto run = testing::simulate_text(text);
  const std::vector<double> y = run.column("y");
  for (double value : y) EXPECT_LE(value, 0.3 + 1e-6);
  EXPECT_NEAR(y.back(), 0.3, 1e-4);
  std::filesystem::remove(plant);
}

TEST(Mpc, APlantFileThatDoesNotFitIsALocatedError) {
  const std::string plant = write_first_order_plant(0.5, 2.0, 0.02);  // not 0.05 s
  try {
    load_model_from_string(loop_netlist(plant, "setpoint: 1"), "mpc.yaml");
    FAIL() << "expected an error";
  } catch (const ModelError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("mpc.yaml:3:"), std::string::npos) << message;
    EXPECT_NE(message.find("parameter 'period'"), std::string::npos) << message;
    EXPECT_NE(message.find("sample_time (0.02 s)"), std::string::npos) << message;
  }
  std::filesystem::remove(plant);
}

}  // namespace
}  // namespace hpsim
