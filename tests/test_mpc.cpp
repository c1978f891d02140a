// The MPC component: its first move against the closed-form minimizer, a closed loop on
// the very plant its model describes reaching the set-point, and its command bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>

#include "framework/io/state_space_file.hpp"
#include "framework/numerics/qp.hpp"
#include "framework/numerics/state_space.hpp"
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
outputs: {y: plant.y, u: controller.u, failed_solves: controller.failed_solves}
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

TEST(Mpc, CommandStartsAndStaysWithinLimitsThatExcludeZero) {
  // u_min = 0.2 > 0: a command held at 0 would make every QP infeasible (u(k) >= 0.2 needs
  // a first move of 0.2 > du_max). Started at 0.2, it moves by at most du_max up to the
  // set-point's u = R/k = 0.5 and the loop settles with y = R.
  const std::string plant = write_first_order_plant(0.5, 2.0, 0.05);
  const auto run = testing::simulate_text(
      loop_netlist(plant,
                   "prediction_horizon: 10, control_horizon: 3, r: 0.01, setpoint: 1, u_min: 0.2, "
                   "u_max: 1, du_max: 0.05"));
  const std::vector<double> u = run.column("u");
  for (std::size_t k = 0; k < u.size(); ++k) {
    EXPECT_GE(u[k], 0.2) << k;
    EXPECT_LE(u[k], 1.0) << k;
    if (k > 0) {
      EXPECT_LE(std::fabs(u[k] - u[k - 1]), 0.05 + 1e-9) << k;
    }
  }
  EXPECT_NEAR(u[0], 0.25, 1e-9) << "the first move from 0.2, at du_max";
  EXPECT_NEAR(u.back(), 0.5, 1e-6);
  EXPECT_NEAR(run.column("y").back(), 1.0, 1e-5);
  EXPECT_EQ(run.column("failed_solves").back(), 0.0);
  std::filesystem::remove(plant);
}

TEST(Mpc, FailedSolvesHoldTheCommandWithinItsLimitsAndAreCounted) {
  // One QP iteration cannot reach this optimum (several move limits become active), so
  // every hit fails and holds the command at its start, 0 clamped into [0.2, 2]. Hits at
  // t = 0, 0.05, .., 4 s: 81 failures.
  const std::string plant = write_first_order_plant(0.5, 2.0, 0.05);
  const auto run = testing::simulate_text(
      loop_netlist(plant,
                   "prediction_horizon: 10, control_horizon: 3, r: 0.01, setpoint: 10, u_min: 0.2, "
                   "u_max: 2, du_max: 0.5, max_iterations: 1"));
  for (double u : run.column("u")) EXPECT_NEAR(u, 0.2, 1e-12);
  EXPECT_EQ(run.column("failed_solves").back(), 81.0);
  EXPECT_EQ(run.column("failed_solves").front(), 1.0) << "the hit at t = 0";
  // The run's summary reports the counter.
  ASSERT_EQ(run.statistics.incidents.size(), 1u);
  EXPECT_EQ(run.statistics.incidents.front().name, "failed_solves");
  EXPECT_EQ(run.statistics.incidents.front().count, 81.0);
  std::filesystem::remove(plant);
}

// The active set of the previous hit as the QP's warm start: the same commands to the QP's
// tolerance, in no more iterations, on a loop whose limits and force band are active.
TEST(Mpc, WarmStartGivesTheColdSolutionInNoMoreIterations) {
  std::string plant = write_first_order_plant(0.5, 2.0, 0.05);
  StateSpaceModel model = read_state_space(plant);
  model.C = Eigen::MatrixXd{{model.C(0, 0)}, {model.C(0, 0)}};
  model.D = Eigen::MatrixXd::Zero(2, 1);
  model.K = Eigen::MatrixXd::Zero(1, 2);
  write_state_space(model, plant);
  auto loop = [&plant](const std::string& warm_start) {
    std::string text = loop_netlist(
        plant,
        "prediction_horizon: 20, control_horizon: 5, r: 0.01, u_min: -0.6, u_max: 0.6, "
        "du_max: 0.2, force_output: 2, force_min: 0 N*s/m, force_max: 0.9 N*s/m, warm_start: " +
            warm_start);
    text.replace(text.find("connections:"), 12,
                 "  rate: {type: signal.constant, value: 1}\n"
                 "  reference: {type: signal.sine, amplitude: 1.5, frequency: 0.5 Hz}\n"
                 "connections:\n  - [rate.y, controller.v]\n  - [reference.y, controller.sp]");
    text.replace(text.find("outputs: {"), 10, "outputs: {iterations: controller.qp_iterations, ");
    return testing::simulate_text(text);
  };
  const auto warm = loop("true");
  const auto cold = loop("false");
  const std::vector<double> u_warm = warm.column("u"), u_cold = cold.column("u");
  ASSERT_EQ(u_warm.size(), u_cold.size());
  int on_a_limit = 0;
  for (std::size_t k = 0; k < u_warm.size(); ++k) {
    EXPECT_NEAR(u_warm[k], u_cold[k], 1e-8) << k;
    if (std::fabs(std::fabs(u_cold[k]) - 0.6) < 1e-9) ++on_a_limit;
  }
  EXPECT_GT(on_a_limit, 10) << "the limits must be active for the warm start to matter";
  const double warm_iterations = warm.column("iterations").back();
  const double cold_iterations = cold.column("iterations").back();
  EXPECT_LE(warm_iterations, cold_iterations);
  EXPECT_GT(cold_iterations, 0.0);
  RecordProperty("warm_iterations", std::to_string(warm_iterations));
  RecordProperty("cold_iterations", std::to_string(cold_iterations));
  std::filesystem::remove(plant);
}

TEST(Mpc, FactorsItsHessianOnceNotAtEveryHit) {
  const std::string plant = write_first_order_plant(0.5, 2.0, 0.05);
  const std::uint64_t before = qp_hessian_factorizations();
  Model model = load_model_from_string(
      loop_netlist(plant, "prediction_horizon: 10, control_horizon: 3, setpoint: 1"), "mpc.yaml");
  const std::uint64_t loaded = qp_hessian_factorizations();
  EXPECT_GE(loaded, before + 1) << "factored when the controller is built";
  const auto run = testing::simulate_model(std::move(model));
  EXPECT_EQ(run.column("u").size(), 81u);
  EXPECT_EQ(qp_hessian_factorizations(), loaded) << "81 hits, no factorization among them";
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
