// Outputs that are expressions over items ({value: EXPRESSION, unit: U}): their values
// against the same arithmetic on the run's SI columns, their units, their located errors,
// and their linearization; and signals that carry a unit.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "framework/io/state_space_file.hpp"
#include "solvers/linearize.hpp"
#include "tests/cli_harness.hpp"
#include "tests/load_errors.hpp"
#include "tests/simulation_run.hpp"
#include "tests/temporary_folder.hpp"

namespace hpsim {
namespace {

using testing::expect_load_error;

// m v' = -c v + k s + u, s' = -v, pushed by a sine force u given in newtons.
const std::string kForcedMass =
    "parameters: {stiffness: 200 N/m}\n"
    "components:\n"
    "  m: {type: translational.mass, mass: 2 kg}\n"
    "  k: {type: translational.spring, stiffness: $stiffness, s0: 5 mm}\n"
    "  c: {type: translational.damper, damping: 4 N*s/m}\n"
    "  g: {type: translational.ground}\n"
    "  f: {type: translational.force}\n"
    "  u: {type: signal.sine, unit: N, amplitude: 3 N, frequency: 2 Hz}\n"
    "connections: [[m.p, k.a, c.a, f.p], [k.b, c.b, g.p], [u.y, f.u]]\n"
    "simulation: {t_end: 1 s, output_interval: 10 ms}\n"
    "outputs:\n"
    "  v: m.p\n"
    "  s: k.s\n"
    "  force: k.force\n";

TEST(OutputExpressions, ValuesAreTheArithmeticOfTheSiColumns) {
  const testing::SimulationRun run = testing::simulate_text(
      kForcedMass +
      "  s_mm: {value: k.s, unit: mm}\n"
      "  power: {value: k.force * m.p}\n"
      "  gap_mm: {value: '1000 * (k.s - 2 mm) + abs(m.p) * 1 s', unit: mm}\n"
      "  deflection: {value: k.force / $stiffness}\n"
      "  scaled: {value: '2 * sqrt(k.s^2 + (m.p * 0.1 s)^2) / max(k.s, 1 mm)'}\n");
  const auto v = run.column("v"), s = run.column("s"), force = run.column("force");
  const auto s_mm = run.column("s_mm"), power = run.column("power"), gap = run.column("gap_mm");
  const auto deflection = run.column("deflection"), scaled = run.column("scaled");
  ASSERT_EQ(v.size(), 101u);
  EXPECT_GT(*std::max_element(v.begin(), v.end()), 1e-3);  // the force moves it
  const auto near = [](double value, double expected) {
    EXPECT_NEAR(value, expected, 1e-12 * std::max(std::abs(expected), 1e-300));
  };
  for (std::size_t i = 0; i < v.size(); ++i) {
    near(s_mm[i], s[i] / 1e-3);
    near(power[i], force[i] * v[i]);
    near(gap[i], (1000 * (s[i] - 2e-3) + std::abs(v[i])) / 1e-3);
    near(deflection[i], force[i] / 200.0);
    near(scaled[i],
         2 * std::sqrt(s[i] * s[i] + (v[i] * 0.1) * (v[i] * 0.1)) / std::max(s[i], 1e-3));
  }
  // Recorded in the unit asked for, or in the SI unit of the expression's dimension.
  EXPECT_EQ(run.model.outputs[run.output("s_mm")].unit, "mm");
  EXPECT_EQ(run.model.outputs[run.output("power")].unit, "W");
  EXPECT_EQ(run.model.outputs[run.output("gap_mm")].unit, "mm");
  EXPECT_EQ(run.model.outputs[run.output("deflection")].unit, "m");
  EXPECT_EQ(run.model.outputs[run.output("scaled")].unit, "1");
}

TEST(OutputExpressions, MismatchedDimensionsAreALocatedError) {
  // Line 15, its value from column 16: the '-' is 4 characters in.
  expect_load_error(kForcedMass + "  bad: {value: k.s - k.force, unit: mm}\n", "net.yaml:15:20",
                    {"output 'bad'", "cannot subtract N from m", "'k.s - k.force'"});
  expect_load_error(kForcedMass + "  bad: {value: 1000 * k.s, unit: bar}\n", "net.yaml:15:34",
                    {"output 'bad': unit 'bar' has dimension Pa, but 1000 * k.s is in m"});
  expect_load_error(kForcedMass + "  bad: {value: k.s^m.p}\n", "net.yaml:15:19",
                    {"exponent must be dimensionless, not m/s"});
  expect_load_error(kForcedMass + "  bad: {value: 2 k.s}\n", "net.yaml:15:18",
                    {"missing operator before 'k.s'"});
}

TEST(OutputExpressions, AMisspeltItemIsLocatedWithASuggestion) {
  expect_load_error(kForcedMass + "  bad: {value: 1000 * k.ss}\n", "net.yaml:15:23",
                    {"output 'bad': component 'k' (translational.spring) has no observable, port "
                     "or variable 'ss' (did you mean 's'?)"});
  expect_load_error(kForcedMass + "  bad: {value: 1000 * kk.s}\n", "net.yaml:15:23",
                    {"output 'bad': unknown component 'kk' in 'kk.s' (did you mean 'k'?)"});
  expect_load_error(kForcedMass + "  bad: {vlaue: k.s}\n", "net.yaml:15:9",
                    {"unknown key 'vlaue'", "(did you mean 'value'?)"});
  expect_load_error(kForcedMass + "  bad: {of: k.s, value: k.s}\n", "net.yaml:15:25",
                    {"has both 'of:' (an item) and 'value:'"});
}

// A subsystem whose output is an expression: recorded in its unit, sensed in SI, and no
// trim target.
class SubsystemExpressionTest : public testing::TemporaryFolderTest {
 protected:
  std::string netlist(const std::string& extra) {
    std::ofstream(folder_ / "stretch.yaml")
        << "subsystem: stretch\n"
           "ports: {a: spring.a, b: spring.b}\n"
           "components:\n"
           "  spring: {type: translational.spring, stiffness: 200 N/m, s0: 5 mm}\n"
           "outputs:\n"
           "  stretch_mm: {value: spring.s - 1 mm, unit: mm}\n";
    return "components:\n"
           "  m: {type: translational.mass, mass: 2 kg}\n"
           "  g: {type: translational.ground}\n"
           "  inner: {subsystem: stretch.yaml}\n"
           "  sensed: {type: signal.sensor, of: inner.stretch_mm, period: 10 ms}\n"
           "connections: [[m.p, inner.a], [inner.b, g.p]]\n"
           "simulation: {t_end: 0.2 s, output_interval: 10 ms}\n"
           "outputs: {s: inner.spring.s, stretch: inner.stretch_mm, sensed: sensed.y}\n" +
           extra;
  }
  std::string path() const { return (folder_ / "net.yaml").string(); }
};

TEST_F(SubsystemExpressionTest, IsRecordedInItsUnitAndSensedInSi) {
  const testing::SimulationRun run =
      testing::simulate_model(load_model_from_string(netlist(""), path()));
  EXPECT_EQ(run.model.outputs[1].unit, "mm");
  const auto s = run.column("s"), stretch = run.column("stretch"), sensed = run.column("sensed");
  ASSERT_EQ(s.size(), 21u);
  EXPECT_GT(s.front() - s.back(), 1e-3);  // the mass moves
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(stretch[i], (s[i] - 1e-3) / 1e-3, 1e-12 * std::abs(stretch[i]));
    // Sampled at each output time and held: the same instant's value, in SI.
    EXPECT_NEAR(sensed[i], s[i] - 1e-3, 1e-12 * std::abs(sensed[i]));
  }
}

TEST_F(SubsystemExpressionTest, IsNoTrimTarget) {
  try {
    load_model_from_string(netlist("trim: {unknowns: [m.mass], targets: {inner.stretch_mm: 0}}\n"),
                           path());
    FAIL() << "an expression trim target loaded";
  } catch (const ModelError& error) {
    EXPECT_EQ(error.where().line, 9);
    EXPECT_EQ(error.where().column, 38);
    EXPECT_NE(std::string(error.what())
                  .find("trim target 'inner.stretch_mm' is an expression output: a trim target "
                        "names a state, a port or an observable"),
              std::string::npos)
        << error.what();
  }
}

StateSpaceModel linearize_text(const std::string& text, const std::vector<std::string>& inputs) {
  const Model model = load_model_from_string(text, "test.yaml");
  System system(model);
  std::vector<double> y, yp;
  start_state(system, model.settings, y, yp);
  std::vector<int> nets;
  for (const std::string& input : inputs) {
    const int component = model.find_component(input.substr(0, input.find('.')));
    const int port = model.components[component].component->declaration().find_port(
        input.substr(input.find('.') + 1));
    nets.push_back(
        system.output_unknown(Output{input, "1", component, OutputSource::kAcross, port, {}}));
  }
  return linear_state_space(system, model.settings.t_start, y, yp, nets, model.outputs);
}

TEST(OutputExpressions, LinearizedRowsAreInTheRecordedUnit) {
  const StateSpaceModel linear = linearize_text(
      kForcedMass +
          "  s_mm: {of: k.s, unit: mm}\n"
          "  force_kN: {of: k.force, unit: kN}\n"
          "  mix: {value: 'm.p * 1 s - 2 * k.s + 0.5 * u.y / $stiffness', unit: mm}\n"
          "  squared: {value: k.force * k.force}\n",
      {"u.y"});
  ASSERT_EQ(linear.num_outputs(), 7);
  EXPECT_EQ(linear.output_units,
            (std::vector<std::string>{"m/s", "m", "N", "mm", "kN", "mm", "kg^2*m^2*s^-4"}));
  EXPECT_EQ(linear.input_units, (std::vector<std::string>{"N"}));
  Eigen::MatrixXd gains(linear.num_outputs(), linear.num_states() + linear.num_inputs());
  gains << linear.C, linear.D;
  const auto row = [&](int o) { return Eigen::RowVectorXd(gains.row(o)); };
  // A state's row scaled exactly; an observable's from the same central differences.
  EXPECT_EQ(row(3), row(1) / 1e-3);
  EXPECT_EQ(row(4), row(2) / 1e3);
  // An affine expression: the same combination of its items' rows (u.y's is D's column).
  Eigen::RowVectorXd input_row = Eigen::RowVectorXd::Zero(gains.cols());
  input_row(linear.num_states()) = 1.0;
  const Eigen::RowVectorXd mix = (row(0) - 2 * row(1) + 0.5 * input_row / 200.0) / 1e-3;
  EXPECT_LT((row(5) - mix).norm(), 1e-12 * mix.norm()) << row(5) << "\n" << mix;
  // A nonlinear one about the operating point: d(F^2) = 2 F dF, with F = k s0 = 1 N there.
  EXPECT_LT((row(6) - 2 * 1.0 * row(2)).norm(), 1e-12 * row(6).norm()) << row(6);
}

// A road given as a table in metres: signals that carry a unit.
const std::string kTableRoad =
    "parameters: {bump: 50 mm}\n"
    "components:\n"
    "  road: {type: signal.table, unit: m, times: [0, 1 s, 2 s], values: [0, 0.5 * $bump, 0]}\n"
    "  in_mm: {type: signal.table, unit: mm, times: [0, 1 s], values: [0, 25]}\n"
    "  tyre: {type: vehicle.tyre_vertical, stiffness: 1e5 N/m, damping: 0, damping_on: hub}\n"
    "  wheel: {type: translational.mass, mass: 100 kg}\n"
    "connections: [[road.y, tyre.road], [tyre.hub, wheel.p]]\n"
    "simulation: {t_end: 2 s, output_interval: 0.5 s}\n";

TEST(SignalUnits, ATableInMetresIsRecordedInMetres) {
  const testing::SimulationRun run =
      testing::simulate_text(kTableRoad + "outputs: {height: road.y, other: in_mm.y}\n");
  EXPECT_EQ(run.model.outputs[0].unit, "m");
  EXPECT_EQ(run.model.outputs[1].unit, "m");  // kept in SI, as any value
  const auto height = run.column("height"), other = run.column("other");
  ASSERT_EQ(height.size(), 5u);
  EXPECT_DOUBLE_EQ(height[2], 0.025);  // t = 1 s: half the bump
  EXPECT_DOUBLE_EQ(height[1], 0.0125);
  EXPECT_DOUBLE_EQ(other[2], 0.025);  // 25 read in mm
  // A road's height is in metres too, its rate in m/s.
  const Model quarter_car =
      load_model(std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/linear.yaml");
  for (const Output& output : quarter_car.outputs) {
    if (output.name == "road") {
      EXPECT_EQ(output.unit, "m");
    } else if (output.name == "road_rate") {
      EXPECT_EQ(output.unit, "m/s");
    }
  }
}

TEST(SignalUnits, ASignalOfAnotherDimensionIsALocatedError) {
  const std::string push =
      "components:\n"
      "  m: {type: translational.mass, mass: 2 kg}\n"
      "  f: {type: translational.force}\n"
      "  u: {type: signal.constant, unit: m, value: 3 mm}\n"
      "connections: [[m.p, f.p], [u.y, f.u]]\n";
  expect_load_error(push, "net.yaml:5:27",
                    {"'u.y' carries m but 'f.u' expects N, of another dimension"});
  expect_load_error(
      "components:\n  u: {type: signal.table, unit: m, times: [0, 1 s], values: [0, 1 bar]}\n",
      "net.yaml:2:65",
      {"component 'u' (signal.table): parameter 'values'", "'1 bar' has dimension Pa but m"});
  expect_load_error("components:\n  u: {type: signal.constant, unit: furlong, value: 1}\n",
                    "net.yaml:2:36",
                    {"parameter 'unit': 'furlong' is not a unit: unknown unit 'furlong'"});
  // Without a unit a source is a plain number, as before, and feeds any input.
  expect_load_error(
      "parameters: {bump: 50 mm}\n"
      "components:\n  u: {type: signal.table, times: [0, 1 s], values: [0, 0.5 * $bump]}\n",
      "net.yaml:3:56", {"'0.5 * $bump' has dimension m but 1 was expected"});
}

// From the command line: the bump model's outputs in mm, kN and g.
class OutputExpressionsCli : public testing::CliTest {
 protected:
  const std::string model_ = std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/bump.yaml";
};

TEST_F(OutputExpressionsCli, TheUnitsFileAndTheMetricsCarryTheDisplayUnits) {
  const testing::CommandResult run =
      hpsim({"run", model_, "-o", "bump.csv", "--t-end", "1 s", "--metrics"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(testing::read_text(work() / "bump.units.csv"),
            "name,unit\ntime,s\nroad_mm,mm\ntravel_mm,mm\ntyre_load_kN,kN\nbody_acc_g,1\n");
  // The bump's crest, 50 mm, is in the table in mm.
  EXPECT_NE(run.out.find("| road_mm | mm | "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(" | 0 | 50 | 50 |"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("| travel_mm | mm | "), std::string::npos) << run.out;
}

TEST_F(OutputExpressionsCli, LinearizeGivesRowsInTheDisplayUnits) {
  const testing::CommandResult linearize =
      hpsim({"linearize", model_, "--input", "road.y", "--output", "travel_mm", "--output",
             "tyre_load_kN", "--save", "bump.yaml"});
  ASSERT_EQ(linearize.exit_code, 0) << linearize.err;
  EXPECT_NE(linearize.out.find("1 inputs (value at road.y, tyre.road [m]), 2 outputs (travel_mm "
                               "[mm], tyre_load_kN [kN])"),
            std::string::npos)
      << linearize.out;
  const StateSpaceModel linear = read_state_space((work() / "bump.yaml").string());
  EXPECT_EQ(linear.output_units, (std::vector<std::string>{"mm", "kN"}));
  EXPECT_EQ(linear.input_units, (std::vector<std::string>{"m"}));
  // travel_mm = 1000 (body.x - wheel.x): exactly those two states' columns.
  for (std::size_t j = 0; j < linear.states.size(); ++j) {
    const double expected = linear.states[j] == "body.x"    ? 1000.0
                            : linear.states[j] == "wheel.x" ? -1000.0
                                                            : 0.0;
    EXPECT_EQ(linear.C(0, static_cast<Eigen::Index>(j)), expected) << linear.states[j];
  }
  // The tyre load per metre of road, in kN: its stiffness, 180000 N/m.
  EXPECT_NEAR(linear.D(1, 0), 180.0, 1e-6);
}

}  // namespace
}  // namespace hpsim
