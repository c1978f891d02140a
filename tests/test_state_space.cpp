// A, B, C, D from the linearization against known matrices, the discretization against
// the matrix exponential's closed form, and the state-space file's round trip and errors.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "framework/io/state_space_file.hpp"
#include "framework/netlist/netlist.hpp"
#include "framework/numerics/state_space.hpp"
#include "solvers/linearize.hpp"
#include "solvers/simulator.hpp"

namespace hpsim {
namespace {

// m v' = -c v + k s + u,  s' = -v: a mass on a spring and damper, pushed by input u.
const char* kForcedMass = R"(
components:
  m: {type: translational.mass, mass: 2 kg}
  k: {type: translational.spring, stiffness: 200 N/m}
  c: {type: translational.damper, damping: 4 N*s/m}
  g: {type: translational.ground}
  f: {type: translational.force}
  u: {type: signal.constant, value: 0}
connections:
  - [m.p, k.a, c.a, f.p]
  - [k.b, c.b, g.p]
  - [u.y, f.u]
outputs: {v: m.p, s: k.s, spring_force: k.force, push: u.y}
)";

struct Linearized {
  Model model;
  StateSpaceModel linear;
};

// About the consistent start state, or (`as_given`) the netlist's start values as they are.
Linearized linearize_text(const std::string& text, const std::vector<std::string>& inputs,
                          bool as_given = false) {
  Linearized result{load_model_from_string(text, "test.yaml"), {}};
  System system(result.model);
  std::vector<double> y = system.start_y(), yp = system.start_yp();
  if (!as_given) start_state(system, result.model.settings, y, yp);
  std::vector<int> nets;
  for (const std::string& input : inputs) {
    const int component = result.model.find_component(input.substr(0, input.find('.')));
    const int port = result.model.components[component].component->declaration().find_port(
        input.substr(input.find('.') + 1));
    nets.push_back(
        system.output_unknown(Output{input, "1", component, OutputSource::kAcross, port, {}}));
  }
  result.linear =
      linear_state_space(system, result.model.settings.t_start, y, yp, nets, result.model.outputs);
  return result;
}

int state_index(const StateSpaceModel& linear, const std::string& name) {
  for (std::size_t i = 0; i < linear.states.size(); ++i) {
    if (linear.states[i] == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no state " << name;
  return 0;
}

TEST(StateSpace, LinearizedForcedMassEqualsItsKnownMatrices) {
  const Linearized result = linearize_text(kForcedMass, {"u.y"});
  const StateSpaceModel& linear = result.linear;
  ASSERT_EQ(linear.num_inputs(), 1);
  ASSERT_EQ(linear.num_outputs(), 4);
  // States: the mass's net velocity, its position and the spring's extension.
  ASSERT_EQ(linear.num_states(), 3);
  const int v = state_index(linear, "velocity at m.p, k.a, c.a, f.p");
  const int s = state_index(linear, "k.s");
  const int x = state_index(linear, "m.x");
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 3), b = Eigen::MatrixXd::Zero(3, 1);
  a(v, v) = -4.0 / 2.0, a(v, s) = 200.0 / 2.0, a(s, v) = -1.0, a(x, v) = 1.0;
  b(v, 0) = 1.0 / 2.0;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(4, 3), d = Eigen::MatrixXd::Zero(4, 1);
  c(0, v) = 1.0, c(1, s) = 1.0, c(2, s) = 200.0;  // spring force k s, an observable
  d(3, 0) = 1.0;                                  // the input itself
  EXPECT_LT((linear.A - a).norm(), 1e-10) << linear.A;
  EXPECT_LT((linear.B - b).norm(), 1e-12) << linear.B;
  // The observable row comes from central differences: 1e-6 relative.
  EXPECT_LT((linear.C - c).norm(), 1e-6 * 200.0) << linear.C;
  EXPECT_LT((linear.D - d).norm(), 1e-9) << linear.D;
}

TEST(StateSpace, EigenvaluesOfAEqualTheModesOfTheDae) {
  const Model model = load_model(std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/linear.yaml");
  System system(model);
  std::vector<double> y, yp;
  start_state(system, model.settings, y, yp);
  const StateSpaceModel linear =
      linear_state_space(system, model.settings.t_start, y, yp, {}, model.outputs);
  const Eigen::VectorXcd eigenvalues = linear.A.eigenvalues();
  const std::vector<Mode> modes = linear_modes(system, model.settings.t_start, y, yp);
  int matched = 0;
  for (const Mode& mode : modes) {
    if (std::abs(mode.eigenvalue) < 1e-6) continue;
    double nearest = INFINITY;
    for (Eigen::Index i = 0; i < eigenvalues.size(); ++i)
      nearest = std::min(nearest, std::abs(eigenvalues(i) - mode.eigenvalue));
    EXPECT_LT(nearest, 1e-8 * std::abs(mode.eigenvalue)) << mode.eigenvalue;
    ++matched;
  }
  EXPECT_EQ(matched, 2);
}

TEST(StateSpace, TheTrucksAHasTheModesOfItsDae) {
  // 170 unknowns, eight proposed-HPD circuits, drained accumulators at rest: A from the
  // elimination and the generalized eigenvalues of the DAE must agree mode for mode. The
  // eight corners are nearly alike, so their modes come in tight clusters, which are
  // ill-conditioned: the two computations agree to 0.3 % (measured), 1 % is claimed.
  const Model model =
      load_model(std::string(HPSIM_SOURCE_DIR) + "/models/truck/passive_proposed_hpd.yaml");
  System system(model);
  std::vector<double> y, yp;
  start_state(system, model.settings, y, yp);
  const StateSpaceModel linear = linear_state_space(system, model.settings.t_start, y, yp, {}, {});
  const Eigen::VectorXcd eigenvalues = linear.A.eigenvalues();
  int compared = 0;
  for (const Mode& mode : linear_modes(system, model.settings.t_start, y, yp)) {
    if (std::abs(mode.eigenvalue) < 0.1 || mode.frequency > 100.0) continue;
    double nearest = INFINITY;
    for (Eigen::Index i = 0; i < eigenvalues.size(); ++i)
      nearest = std::min(nearest, std::abs(eigenvalues(i) - mode.eigenvalue));
    EXPECT_LT(nearest, 1e-2 * std::abs(mode.eigenvalue)) << mode.eigenvalue;
    ++compared;
  }
  EXPECT_GE(compared, 15);
}

TEST(StateSpace, AConstraintBetweenStatesIsReportedAsNotIndexOne) {
  // A prescribed motion imposes the velocity of a mass: its velocity is no longer free.
  const char* text = R"(
components:
  m: {type: translational.mass, mass: 1 kg}
  drive: {type: translational.prescribed_motion, kind: sine, amplitude: 0.01 m, frequency: 1 Hz}
connections:
  - [m.p, drive.p]
outputs: {v: m.p}
)";
  try {
    linearize_text(text, {}, true);  // no consistent state exists to start from
    FAIL() << "expected an index error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("not index 1"), std::string::npos) << error.what();
  }
}

TEST(StateSpace, ZeroOrderHoldDiscretizationMatchesTheClosedForm) {
  // x' = -a x + b u: A_d = exp(-a T), B_d = b (1 - exp(-a T)) / a.
  StateSpaceModel continuous;
  const double a = 3.0, b = 2.0, period = 0.05;
  continuous.A = Eigen::MatrixXd::Constant(1, 1, -a);
  continuous.B = Eigen::MatrixXd::Constant(1, 1, b);
  continuous.C = Eigen::MatrixXd::Identity(1, 1);
  continuous.D = Eigen::MatrixXd::Zero(1, 1);
  const StateSpaceModel discrete = discretize(continuous, period);
  EXPECT_NEAR(discrete.A(0, 0), std::exp(-a * period), 1e-14);
  EXPECT_NEAR(discrete.B(0, 0), b * (1.0 - std::exp(-a * period)) / a, 1e-14);
  // An undamped oscillator: A_d is the rotation by w T.
  continuous.A = Eigen::MatrixXd{{0.0, 1.0}, {-4.0, 0.0}};
  continuous.B = Eigen::MatrixXd{{0.0}, {1.0}};
  continuous.C = Eigen::MatrixXd{{1.0, 0.0}};
  continuous.D = Eigen::MatrixXd::Zero(1, 1);
  const StateSpaceModel oscillator = discretize(continuous, period);
  const double w = 2.0;
  EXPECT_NEAR(oscillator.A(0, 0), std::cos(w * period), 1e-14);
  EXPECT_NEAR(oscillator.A(0, 1), std::sin(w * period) / w, 1e-14);
  EXPECT_NEAR(oscillator.B(0, 0), (1.0 - std::cos(w * period)) / (w * w), 1e-14);
}

class StateSpaceFile : public ::testing::Test {
 protected:
  std::string path_ = (std::filesystem::temp_directory_path() /
                       ("hpsim_ss_" + std::to_string(::getpid()) + ".yaml"))
                          .string();
  void TearDown() override { std::filesystem::remove(path_); }
  void write(const std::string& text) { std::ofstream(path_) << text; }
  std::string error_of() {
    try {
      read_state_space(path_);
    } catch (const ModelError& error) {
      return error.what();
    }
    return "";
  }
};

TEST_F(StateSpaceFile, RoundTripsEveryEntryExactly) {
  StateSpaceModel model;
  model.discrete = true;
  model.sample_time = 0.01;
  model.A = Eigen::MatrixXd{{0.9, 0.1}, {-0.2, 0.7}};
  model.B = Eigen::MatrixXd{{0.0}, {1.0 / 3.0}};
  model.C = Eigen::MatrixXd{{1.0, 0.0}};
  model.D = Eigen::MatrixXd{{0.0}};
  model.K = Eigen::MatrixXd{{0.9}, {-0.2}};
  model.fit_percent = 94.45;
  model.source = "test";
  write_state_space(model, path_);
  const StateSpaceModel read = read_state_space(path_);
  EXPECT_TRUE(read.discrete);
  EXPECT_EQ(read.sample_time, 0.01);
  EXPECT_EQ(read.A, model.A);
  EXPECT_EQ(read.B, model.B);
  EXPECT_EQ(read.K, model.K);
  EXPECT_EQ(read.fit_percent, 94.45);
  EXPECT_EQ(read.inputs, std::vector<std::string>{"u1"});
}

TEST_F(StateSpaceFile, ErrorsNameTheLineTheMatrixAndWhatWasExpected) {
  write("kind: discrete\nsample_time: 0.01\nA: [[1, 0], [0]]\nB: [[1], [0]]\nC: [[1, 0]]\n");
  EXPECT_NE(error_of().find(":3:"), std::string::npos) << error_of();
  EXPECT_NE(error_of().find("row 2 of 'A' has 1 entries, row 1 has 2"), std::string::npos);
  write("kind: discrete\nsample_time: 0.01\nA: [[1, x]]\nB: [[1]]\nC: [[1]]\n");
  EXPECT_NE(error_of().find("'A' row 1 entry 2 must be a number, not 'x'"), std::string::npos)
      << error_of();
  write("kind: discrete\nsample_time: 0.01\nA: [[1, 0], [0, 1]]\nB: [[1]]\nC: [[1, 0]]\n");
  EXPECT_NE(error_of().find("B must have 2 rows"), std::string::npos) << error_of();
  write("kind: discrete\nA: [[1]]\nB: [[1]]\nC: [[1]]\n");
  EXPECT_NE(error_of().find("needs 'sample_time:'"), std::string::npos) << error_of();
  write("kind: sampled\nA: [[1]]\nB: [[1]]\nC: [[1]]\n");
  EXPECT_NE(error_of().find("'kind:' must be 'discrete' or 'continuous'"), std::string::npos);
  write("kind: continuous\nA: [[1]]\nB: [[1]]\n");
  EXPECT_NE(error_of().find("has no 'C:'"), std::string::npos) << error_of();
}

}  // namespace
}  // namespace hpsim
