// The trim: parameters solved with the start state so that named states rest where asked.
// Closed forms (a mass on a preloaded spring, two masses in series, a weight found from a
// spring force), the truck's trimmed rest against its settle, and the errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "solvers/static_equilibrium.hpp"
#include "tests/cli_harness.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

constexpr double kG = 9.80665;

// A mass hanging on a spring from the ground: `spring` completes the spring's entry,
// `rest` (line 10, a trim) follows the outputs, `start` is the start procedure.
std::string hanging_mass(const std::string& spring, const std::string& rest,
                         const std::string& start,
                         const std::string& parameters = "m: 2 kg, f: 0 N, k: 1000 N/m") {
  return "parameters: {" + parameters +
         "}\n"
         "components:\n"
         "  ground: {type: translational.ground}\n"
         "  spring: {type: translational.spring, stiffness: $k" +
         spring +
         "}\n"
         "  mass: {type: translational.mass, mass: $m, gravity: true}\n"
         "connections:\n"
         "  - [ground.p, spring.a]\n"
         "  - [spring.b, mass.p]\n"
         "outputs: {x: mass.x, s: spring.s, force: spring.force}\n" +
         rest + "simulation: {t_end: 0.5 s, start: " + start + "}\n";
}

double trimmed(const testing::SimulationRun& run, const std::string& name) {
  for (const TrimmedValue& value : run.statistics.trimmed) {
    if (value.name == name) return value.value;
  }
  ADD_FAILURE() << "nothing trimmed named " << name;
  return NAN;
}

// The largest |value| of output `name` over the run.
double largest(const testing::SimulationRun& run, const std::string& name) {
  double most = 0.0;
  for (double value : run.column(name)) most = std::max(most, std::fabs(value));
  return most;
}

TEST(Trim, TheStaticSolveFindsThePreloadThatHoldsAMassWithItsSpringAtItsInstalledLength) {
  // Held at s = 0, the spring carries the weight by its preload alone: f = -m g (a
  // tension, negative: it pushes the mass up). Nothing then moves in the run.
  const auto run = testing::simulate_text(hanging_mass(
      ", preload: $f", "trim: {unknowns: [f], targets: {spring.s: 0 m}}\n", "equilibrium"));
  EXPECT_NEAR(trimmed(run, "f"), -2.0 * kG, 1e-10);
  ASSERT_EQ(run.statistics.trimmed.size(), 1u);
  EXPECT_EQ(run.statistics.trimmed[0].unit, "N");
  EXPECT_LT(largest(run, "s"), 1e-12);
  EXPECT_LT(largest(run, "x"), 1e-12);
}

TEST(Trim, ASettlingMassComesToRestAtTheHeightAsked) {
  // With `start: settle` positions move: the mass rests at x with the spring extended by x
  // (it starts at its free length), so k x + f = -m g: f = -m g - k x.
  for (const double x : {0.0, -0.05, 0.02}) {
    const auto run = testing::simulate_text(hanging_mass(
        ", preload: $f", "trim: {unknowns: [f], targets: {mass.x: " + std::to_string(x) + " m}}\n",
        "settle"));
    const double f = -2.0 * kG - 1000.0 * x;
    EXPECT_NEAR(trimmed(run, "f"), f, 1e-8 * std::fabs(f)) << "x = " << x;
    const std::vector<double> positions = run.column("x");
    for (double position : positions) EXPECT_NEAR(position, x, 1e-9) << "x = " << x;
    EXPECT_NEAR(run.column("s").front(), x, 1e-9);
    EXPECT_GT(run.statistics.trim_steps, 0);
  }
}

TEST(Trim, TwoMassesInSeriesTakeTwoPreloadsOneThroughAnExpression) {
  // ground -k1- m1 -k2- m2. At rest spring 1 carries both weights and spring 2 the lower
  // one: k1 x1 + f1 = -(m1 + m2) g and k2 (x2 - x1) + f2 = -m2 g. Spring 2's preload is
  // 2 $half: the trim solves `half` through that expression.
  const double m1 = 3.0, m2 = 1.5, k1 = 2000.0, k2 = 500.0;
  const auto netlist = [&](const std::string& targets, const std::string& start) {
    return fmt::format(
        "parameters: {{f1: 0 N, half: 0 N}}\n"
        "components:\n"
        "  ground: {{type: translational.ground}}\n"
        "  spring1: {{type: translational.spring, stiffness: {} N/m, preload: $f1}}\n"
        "  upper: {{type: translational.mass, mass: {} kg, gravity: true}}\n"
        "  spring2: {{type: translational.spring, stiffness: {} N/m, preload: 2 * $half}}\n"
        "  lower: {{type: translational.mass, mass: {} kg, gravity: true}}\n"
        "connections:\n"
        "  - [ground.p, spring1.a]\n"
        "  - [spring1.b, upper.p, spring2.a]\n"
        "  - [spring2.b, lower.p]\n"
        "outputs: {{x1: upper.x, x2: lower.x}}\n"
        "trim: {{unknowns: [f1, half], targets: {}}}\n"
        "simulation: {{t_end: 0.2 s, start: {}}}\n",
        k1, m1, k2, m2, targets, start);
  };
  // Static solve: both springs held at their installed lengths.
  const auto held =
      testing::simulate_text(netlist("{spring1.s: 0 m, spring2.s: 0 m}", "equilibrium"));
  EXPECT_NEAR(trimmed(held, "f1"), -(m1 + m2) * kG, 1e-9);
  EXPECT_NEAR(trimmed(held, "half"), -m2 * kG / 2.0, 1e-9);
  // Settling: the masses rest where asked.
  const double x1 = -0.01, x2 = 0.03;
  const auto moved = testing::simulate_text(
      netlist(fmt::format("{{upper.x: {} m, lower.x: {} m}}", x1, x2), "settle"));
  // To the settle's tolerance: each step balances its equations to 1e-10 of their scale.
  const double f1 = -(m1 + m2) * kG - k1 * x1, half = (-m2 * kG - k2 * (x2 - x1)) / 2.0;
  EXPECT_NEAR(trimmed(moved, "f1"), f1, 1e-8 * std::fabs(f1));
  EXPECT_NEAR(trimmed(moved, "half"), half, 1e-8 * std::fabs(half));
  EXPECT_NEAR(moved.column("x1").back(), x1, 1e-9);
  EXPECT_NEAR(moved.column("x2").back(), x2, 1e-9);
}

TEST(Trim, AnObservableTargetFindsTheMassThatLoadsTheSpringSo) {
  // The spring's force (an observable) at rest is -m g: asking for -30 N trims the mass
  // to 30 N / g, whatever the spring's deflection comes to.
  const auto run = testing::simulate_text(hanging_mass(
      ", preload: -5 N", "trim: {unknowns: [mass.mass], targets: {spring.force: -30 N}}\n",
      "equilibrium"));
  EXPECT_NEAR(trimmed(run, "mass.mass"), 30.0 / kG, 1e-9);
  EXPECT_NEAR(run.column("force").front(), -30.0, 1e-8);
  EXPECT_NEAR(run.column("s").front(), (-30.0 + 5.0) / 1000.0, 1e-11);
}

TEST(Trim, AHeldSignalIsAtItsHeldValueOnlyWhileTheTrimIsSolved) {
  // A push of 10 N on the mass, held at 0 while trimming: the preload is trimmed for the
  // mass alone (-m g), and the settle then finds the mass 10 N / k above where the trim
  // put it. Without the hold the preload takes the push too. The push is a signal in
  // newtons, and so is its held value.
  const std::string push =
      "  push: {type: translational.force}\n"
      "  push_value: {type: signal.constant, unit: N, value: 10 N}\n";
  const auto netlist = [&](const std::string& hold) {
    std::string text = hanging_mass(
        ", preload: $f", "trim: {unknowns: [f], targets: {mass.x: 0 m}" + hold + "}\n", "settle");
    text.insert(text.find("connections:\n"), push);
    text.replace(text.find("[spring.b, mass.p]"), 18, "[spring.b, mass.p, push.p]");
    text.insert(text.find("outputs:"), "  - [push_value.y, push.u]\n");
    return text;
  };
  const auto held = testing::simulate_text(netlist(", hold: {push_value.y: 0 N}"));
  EXPECT_NEAR(trimmed(held, "f"), -2.0 * kG, 1e-8 * 2.0 * kG);
  // The settle's damping (1e5 N s/m on 1000 N/m: a 100 s time constant) leaves e^-10 of
  // the way after its 1000 s.
  EXPECT_NEAR(held.column("x").front(), 10.0 / 1000.0, 1e-6);
  const auto pushed = testing::simulate_text(netlist(""));
  EXPECT_NEAR(trimmed(pushed, "f"), -2.0 * kG + 10.0, 1e-8 * 2.0 * kG);
  EXPECT_NEAR(pushed.column("x").front(), 0.0, 1e-9);
}

// The truck of models/truck/ on its Case 1 road, with the outputs the rest state is
// judged by.
Model truck_with_rest_outputs() {
  std::string outputs = "outputs:\n  pitch: truck.body.pitch\n  roll: truck.body.roll\n";
  for (int k = 1; k <= 8; ++k) {
    outputs += fmt::format(
        "  damper_{0}: truck.corner{0}.damper.force\n  spring_{0}: truck.corner{0}.spring.force\n"
        "  stroke_{0}: truck.corner{0}.damper.stroke\n  p_{0}: truck.corner{0}.damper.p_rebound\n"
        "  p_compression_{0}: truck.corner{0}.damper.p_compression\n",
        k);
  }
  const std::string truck_dir = std::string(HPSIM_SOURCE_DIR) + "/models/truck/";
  return load_model_from_string(
      "include_parameters: " + truck_dir +
          "parameters.yaml\ncomponents:\n  truck: {subsystem: " + truck_dir + "truck.yaml}\n" +
          outputs + "simulation: {t_end: 0.1 s, rtol: 1e-5, start: settle}\n",
      truck_dir + "rest.yaml");
}

TEST(Trim, TheTruckRestsLevelAndItsSettleKeepsTheTrimmedRodForces) {
  const Model model = truck_with_rest_outputs();
  System system(model);
  const auto outputs_at = [&](const std::vector<double>& y) {
    std::vector<double> values(model.outputs.size());
    const std::vector<double> at_rest(y.size(), 0.0);
    system.outputs(0.0, y.data(), at_rest.data(), values.data());
    return values;
  };
  const auto index = [&](const std::string& name) {
    for (std::size_t i = 0; i < model.outputs.size(); ++i) {
      if (model.outputs[i].name == name) return i;
    }
    ADD_FAILURE() << name;
    return std::size_t{0};
  };
  std::vector<double> rest = system.start_y();
  const EquilibriumReport report = solve_trimmed_rest(system, 0.0, model.settings.settle_time,
                                                      model.settings.settle_damping, rest);
  ASSERT_EQ(report.trimmed.size(), 3u);
  const std::vector<double> trimmed_outputs = outputs_at(rest);
  // What the settle then gives, starting from there.
  std::vector<double> settled_y, settled_yp;
  start_state(system, model.settings, settled_y, settled_yp);
  const std::vector<double> settled = outputs_at(settled_y);
  EXPECT_LT(std::fabs(trimmed_outputs[index("pitch")]), 1e-10);
  EXPECT_LT(std::fabs(trimmed_outputs[index("roll")]), 1e-10);
  EXPECT_LT(std::fabs(settled[index("pitch")]), 1e-8);
  EXPECT_LT(std::fabs(settled[index("roll")]), 1e-8);
  const double rod_area = std::numbers::pi / 4.0 * 0.03 * 0.03;
  double support = 0.0, mean_stroke = 0.0;
  for (int k = 1; k <= 8; ++k) {
    const std::string corner = std::to_string(k);
    const double rod_force = trimmed_outputs[index("damper_" + corner)];
    // The settle from the trimmed rest moves nothing: the rod forces stay.
    EXPECT_NEAR(settled[index("damper_" + corner)], rod_force, 1e-6 * std::fabs(rod_force))
        << "corner " << corner;
    // At rest both chambers are at one pressure: the force is that pressure, less the
    // atmosphere's, on the rod's area (pushing the rod out: negative).
    const double p = trimmed_outputs[index("p_" + corner)];
    EXPECT_NEAR(trimmed_outputs[index("p_compression_" + corner)], p, 1e-6 * p);
    EXPECT_NEAR(rod_force, -(p - 101325.0) * rod_area, 1e-6 * std::fabs(rod_force))
        << "corner " << corner;
    support += rod_force + trimmed_outputs[index("spring_" + corner)];
    mean_stroke += trimmed_outputs[index("stroke_" + corner)] / 8.0;
  }
  // Springs and dampers carry the body's weight, and the dampers are at mid-stroke on
  // average (the heave target).
  EXPECT_NEAR(support, -16000.0 * kG, 1e-6 * 16000.0 * kG);
  EXPECT_LT(std::fabs(mean_stroke), 1e-7);
  std::cout << "trimmed truck: level_a " << report.trimmed[0].value << " m, level_b "
            << report.trimmed[1].value << ", level_c " << report.trimmed[2].value << "; rod forces";
  for (int k = 1; k <= 8; ++k)
    std::cout << " " << trimmed_outputs[index("damper_" + std::to_string(k))];
  std::cout << " N\n";
}

// The what() of the ModelError that loading `text` throws.
std::string load_error(const std::string& text) {
  try {
    load_model_from_string(text, "trim.yaml");
  } catch (const ModelError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no ModelError for:\n" << text;
  return "";
}

// The what() of the SimulationError that running `text` throws.
std::string run_error(const std::string& text) {
  try {
    testing::simulate_text(text, "trim.yaml");
  } catch (const SimulationError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no SimulationError for:\n" << text;
  return "";
}

void expect_parts(const std::string& message, const std::vector<std::string>& parts) {
  for (const std::string& part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << "no '" << part << "' in: " << message;
}

TEST(TrimErrors, AsManyTargetsAsUnknowns) {
  const std::string message = load_error(hanging_mass(
      ", preload: $f", "trim: {unknowns: [f], targets: {spring.s: 0 m, mass.x: 0 m}}\n", "settle"));
  expect_parts(message,
               {"trim.yaml:10:7: ", "solves 1 unknown (f) for 2 targets (spring.s, mass.x)",
                "as many targets as unknowns"});
}

TEST(TrimErrors, UnknownsMustBeRealParametersOfTheFileOrOfItsComponents) {
  expect_parts(
      load_error(hanging_mass("", "trim: {unknowns: [q], targets: {spring.s: 0 m}}\n", "settle")),
      {"trim.yaml:10:19: ", "trim unknown 'q': this file has no parameter 'q'",
       "parameters: m, f, k"});
  expect_parts(load_error(hanging_mass(
                   "", "trim: {unknowns: [spring.stiff], targets: {spring.s: 0 m}}\n", "settle")),
               {"trim.yaml:10:19: ",
                "component 'spring' (translational.spring) has no real parameter "
                "'stiff'",
                "stiffness, preload"});
  expect_parts(load_error(hanging_mass("", "trim: {unknowns: [kind], targets: {spring.s: 0 m}}\n",
                                       "settle", "m: 2 kg, f: 0 N, k: 1000 N/m, kind: sine")),
               {"trim.yaml:10:19: ", "trim unknown 'kind' holds the word 'sine'"});
  expect_parts(
      load_error(hanging_mass(", preload: $f",
                              "trim: {unknowns: [f, f], targets: {spring.s: 0 m, mass.x: 0 m}}\n",
                              "settle")),
      {"trim.yaml:10:22: ", "trim unknown 'f' is already solved for (listed at trim.yaml:10:19)"});
}

TEST(TrimErrors, TargetsMustNameAStateOrObservableWithAValueInItsUnit) {
  expect_parts(
      load_error(hanging_mass(", preload: $f", "trim: {unknowns: [f], targets: {spring.q: 0 m}}\n",
                              "settle")),
      {"trim.yaml:10:33: ", "trim target 'spring.q'", "no observable, port or variable 'q'"});
  expect_parts(load_error(hanging_mass(
                   ", preload: $f", "trim: {unknowns: [f], targets: {spring.s: 2 N}}\n", "settle")),
               {"trim.yaml:10:43: ", "trim target 'spring.s'", "has dimension", "but m"});
  expect_parts(load_error(hanging_mass(", preload: $f",
                                       "trim: {unknowns: [f], targets: [spring.s]}\n", "settle")),
               {"trim.yaml:10:32: ", "'targets:' must be a non-empty map"});
  expect_parts(load_error(hanging_mass(", preload: $f", "trim: {unknown: [f]}\n", "settle")),
               {"trim.yaml:10:8: ", "unknown key 'unknown' in 'trim:'"});
}

TEST(TrimErrors, OnlySignalOutputsCanBeHeld) {
  expect_parts(load_error(hanging_mass(", preload: $f",
                                       "trim: {unknowns: [f], targets: {mass.x: 0 m}, "
                                       "hold: {spring.a: 0}}\n",
                                       "settle")),
               {"trim.yaml:10:54: ", "trim hold 'spring.a' must name a signal output"});
}

TEST(TrimErrors, AnUnknownMustActLinearlyOnParametersOfTheEquations) {
  expect_parts(
      load_error(hanging_mass("", "trim: {unknowns: [f], targets: {spring.s: 0 m}}\n", "settle")),
      {"trim.yaml:10:19: ", "trim unknown 'f' acts on no component parameter"});
  expect_parts(
      load_error(hanging_mass(", preload: $f * $f / (1 N)",
                              "trim: {unknowns: [f], targets: {spring.s: 0 m}}\n", "settle")),
      {"trim.yaml:10:19: ", "acts on parameter 'preload' of component 'spring'", "nonlinearly"});
  expect_parts(
      load_error(hanging_mass(", s0: $f / (1000 N/m)",
                              "trim: {unknowns: [f], targets: {spring.s: 0 m}}\n", "settle")),
      {"trim.yaml:10:19: ", "changes the start value of 'spring.s'"});
}

TEST(TrimErrors, WithTheStaticSolveAPositionCannotBeATarget) {
  const std::string message = run_error(hanging_mass(
      ", preload: $f", "trim: {unknowns: [f], targets: {mass.x: 0 m}}\n", "equilibrium"));
  expect_parts(message, {"trim.yaml:10:33: trim target 'mass.x': nothing the solve may change "
                         "moves it",
                         "with `start: settle` positions move"});
}

TEST(TrimErrors, AnUnreachableTargetSaysWhereTheSolveGaveUp) {
  // A spring held at its installed length carries its preload whatever its stiffness:
  // no stiffness makes it hold the mass.
  const std::string message = run_error(hanging_mass(
      ", preload: -5 N", "trim: {unknowns: [spring.stiffness], targets: {spring.s: 0 m}}\n",
      "equilibrium"));
  expect_parts(message, {"static equilibrium not found",
                         "trim unknowns at the last iterate: "
                         "spring.stiffness = ",
                         "targets: spring.s = "});
}

TEST(TrimErrors, AValueTheComponentRefusesIsNamed) {
  // A pulling spring force of +30 N would need a negative mass.
  const std::string message = run_error(hanging_mass(
      ", preload: -5 N", "trim: {unknowns: [mass.mass], targets: {spring.force: 30 N}}\n",
      "equilibrium"));
  expect_parts(message,
               {"the trim gave a component values it refuses",
                "component 'mass' (translational.mass): parameter 'mass'", "out of bounds"});
}

class TrimCli : public testing::CliTest {};

TEST_F(TrimCli, TheRunSummaryPrintsTheTrimmedValues) {
  std::ofstream(work() / "mass.yaml") << hanging_mass(
      ", preload: $f", "trim: {unknowns: [f], targets: {spring.s: 0 m}}\n", "equilibrium");
  const testing::CommandResult run = hpsim({"run", "mass.yaml", "-o", "out.csv"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("  trimmed: f = -19.6133 N\n"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace hpsim
