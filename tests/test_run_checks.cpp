// What a run checks while it goes: modes consistent after every restart, physical ranges
// at every accepted step, exceptions and non-finite values from component code named, and
// failures that point at their cause.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/plugin.hpp"
#include "framework/core/registry.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "solvers/static_equilibrium.hpp"
#include "tests/cli_harness.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {

// A liquid volume whose flow law has an infinite slope at its start pressure:
// q = C dp/dt + g sqrt(p - p0). Its residual is finite there, its Jacobian is not.
class RootLawVolume final : public ComponentBase<RootLawVolume> {
 public:
  static constexpr const char* kDescription = "Test-only: a flow law with an infinite slope.";
  explicit RootLawVolume(Builder& b) {
    port_ = b.port("a", Domain::kHydraulic, "fluid connection");
    b.uses_across_derivative(port_);
    b.across_start(port_, 1e5);
  }
  template <class S>
  void residual(Equations<S>& x) const {
    x.add_through(port_, 1e-12 * x.across_derivative(port_) + 1e-9 * sqrt(x.across(port_) - 1e5));
  }

 private:
  PortId port_;
};

namespace {

void register_test_components() {
  static const bool registered = [] {
    testing::register_test_component<RootLawVolume>("test.root_law_volume",
                                                    "tests/test_run_checks.cpp");
    load_plugin(HPSIM_THROWING_PLUGIN);
    return true;
  }();
  (void)registered;
}

// Collects what a run reports as it goes.
struct Warnings final : RunMonitor {
  std::vector<std::string> messages;
  void warning(const std::string& message) override { messages.push_back(message); }
};

struct Outcome {
  SolverStatistics statistics;
  std::vector<std::string> warnings;
  std::string error;  // what() of the SimulationError, "" if the run completed
};

Outcome run_text(const std::string& text, const LoadOptions& options = {}) {
  register_test_components();
  const Model model = load_model_from_string(text, "checks.yaml", options);
  System system(model);
  MemoryRecorder recorder;
  Warnings warnings;
  Outcome outcome;
  try {
    outcome.statistics = simulate(system, model.settings, recorder, &warnings);
  } catch (const SimulationError& error) {
    outcome.error = error.what();
  }
  outcome.warnings = warnings.messages;
  return outcome;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ModesAfterRestarts, EveryQuarterCarKeepsItsTyreLoadAtOrAboveZero) {
  // On the random-step road a step down can carry the road away from the tyre at a sample
  // hit: the lift-off must happen there, not be missed (the linear car recorded -9 kN).
  const double static_load = (2100.0 + 600.0) * 9.80665;
  for (const char* car : {"linear", "hydraulic", "hydro_pneumatic", "proposed_hpd"}) {
    const auto run = testing::simulate_file(std::string("models/quarter_car/") + car + ".yaml");
    EXPECT_TRUE(run.statistics.violations.empty())
        << car << ": " << run.statistics.violations.front().message();
    EXPECT_GT(run.statistics.zero_crossing_events, 0) << car << ": the tyre never left the road";
    double lowest = kInfinity;
    for (double change : run.column("tyre_load")) lowest = std::min(lowest, static_load + change);
    // 1e-3 N: the load of 5 nm of tyre compression, far below what the lift-off event
    // leaves undetected.
    EXPECT_GE(lowest, -1e-3) << car;
  }
}

TEST(ModesAfterRestarts, ThePassiveTruckKeepsEveryTyreLoadAtOrAboveZero) {
  const auto run = testing::simulate_file("models/truck/passive_proposed_hpd.yaml");
  for (const RangeViolation& violation : run.statistics.violations) {
    ADD_FAILURE() << violation.message();
  }
}

TEST(ModesAfterRestarts, AStepThatLeavesATyreInTheAirLiftsItOffAtTheStep) {
  // The road drops 0.3 m at t = 0.5 s under a wheel resting with 5 mm of compression: at
  // once under a tyre that damps its hub velocity, or over 5 ms under one that damps its
  // deflection rate (the road's rate is then bounded).
  for (const auto& [rise_time, law] : {std::pair{"0 s", "hub"}, std::pair{"5 ms", "relative"}}) {
    const Outcome outcome = run_text(fmt::format(R"(
components:
  road: {{type: vehicle.road, kind: random_steps, min: -0.3 m, max: -0.3 m, period: 1 s,
         first_step: 0.5 s, rise_time: {}}}
  tyre: {{type: vehicle.tyre_vertical, stiffness: 200 kN/m, damping: 500 N*s/m, damping_on: {}}}
  wheel: {{type: translational.mass, mass: 100 kg, gravity: true}}
connections:
  - [road.y, tyre.road]
  - [road.dy, tyre.road_rate]
  - [tyre.hub, wheel.p]
outputs: {{force: tyre.force}}
simulation: {{t_end: 0.6 s, output_interval: 1 ms, start: equilibrium}}
)",
                                                 rise_time, law));
    EXPECT_TRUE(outcome.error.empty()) << outcome.error;
    EXPECT_TRUE(outcome.statistics.violations.empty()) << outcome.warnings.front();
    // Lift-off at the step; free fall from 0.5 s needs sqrt(2 * 0.295 / g) = 0.245 s to land.
    EXPECT_EQ(outcome.statistics.zero_crossing_events, 1) << law;
  }
}

const std::string kDrainedVolume =
    testing::read_text(std::string(HPSIM_SOURCE_DIR) + "/tests/data/drained_volume.yaml");

TEST(PhysicalRanges, AVolumeDrawnBelowItsVapourPressureWarnsOnceWithTheCrossingTime) {
  const Outcome outcome = run_text(kDrainedVolume);
  ASSERT_TRUE(outcome.error.empty()) << outcome.error;
  ASSERT_EQ(outcome.statistics.violations.size(), 1u);
  ASSERT_EQ(outcome.warnings.size(), 1u);  // once, however many steps are outside
  const RangeViolation& violation = outcome.statistics.violations.front();
  EXPECT_EQ(violation.component, "tank");
  EXPECT_EQ(violation.subject, "pressure at port a");
  EXPECT_GT(violation.steps, 1);
  // p = p0 - (B / V) q t is linear: the interpolated crossing is exact to round-off.
  const double q = 1e-3 / 60.0, p0 = 2e5, vapour = 2000.0;
  const double crossing = (p0 - vapour) * 1e-3 / (1.5e9 * q);
  EXPECT_NEAR(violation.crossing_time, crossing, 1e-9 * crossing);
  EXPECT_LE(violation.value, vapour);
  EXPECT_LT(violation.worst_value, violation.value);  // it kept falling
  for (const char* part :
       {"checks.yaml:5:3", "component 'tank' (hydraulic.volume)", "pressure at port a",
        ">= 2000 Pa", "crossed the bound near t = 0.00792"}) {
    EXPECT_TRUE(contains(outcome.warnings.front(), part))
        << part << " in " << outcome.warnings.front();
  }
}

TEST(PhysicalRanges, OnViolationErrorStopsTheRunThere) {
  LoadOptions strict;
  strict.strict = true;
  const Outcome outcome = run_text(kDrainedVolume, strict);
  for (const char* part : {"simulation stopped at t = 0.0083", "component 'tank'", "hint:"}) {
    EXPECT_TRUE(contains(outcome.error, part)) << part << " in " << outcome.error;
  }
  std::string netlist = kDrainedVolume;
  netlist.replace(netlist.find("t_end: 2 s"), 10, "t_end: 2 s, on_violation: error");
  EXPECT_TRUE(contains(run_text(netlist).error, "simulation stopped at t = 0.0083"));
}

TEST(PhysicalRanges, AChamberDrainedFastWarnsThenItsFailureNamesTheNonFiniteValueFirst) {
  const Outcome outcome = run_text(R"(
components:
  pump: {type: hydraulic.flow_source, flow: -100 L/min}
  tank: {type: hydraulic.chamber, volume: 1 L, p0: 2 bar}
connections:
  - [pump.a, tank.a]
outputs: {p: tank.a}
simulation: {t_end: 2 s}
)");
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_TRUE(contains(outcome.warnings.front(), "> 0 Pa")) << outcome.warnings.front();
  const std::string& error = outcome.error;
  const auto non_finite = error.find("non-finite residual");
  ASSERT_NE(non_finite, std::string::npos) << error;
  EXPECT_LT(non_finite, error.find("largest weighted local errors")) << error;
  EXPECT_TRUE(contains(error, "earlier, outside its physical range")) << error;
  EXPECT_FALSE(contains(error, "raise simulation.max_steps")) << error;
}

// 200 kg hanging from a through-rod damper whose chambers an orifice joins: it sinks until
// the end stop carries it.
std::string hanging_load(const std::string& stop_stiffness, const std::string& simulation) {
  return R"(
components:
  frame: {type: translational.ground}
  cylinder: {type: hydraulic.cylinder, piston_diameter: 50 mm, rod_diameter: 20 mm,
             through_rod: true, stroke: 0.1 m, p0: 20 bar, stop_stiffness: )" +
         stop_stiffness + R"(}
  orifice: {type: hydraulic.orifice, diameter: 3 mm}
  load: {type: translational.mass, mass: 200 kg, gravity: true}
connections:
  - [frame.p, cylinder.body]
  - [cylinder.rod, load.p]
  - [cylinder.rebound, orifice.a]
  - [cylinder.compression, orifice.b]
outputs: {z: cylinder.z}
simulation: )" +
         simulation + "\n";
}

TEST(PhysicalRanges, AStrokePastItsEndStopIsAViolation) {
  // The default stop carries the load with 20 um of penetration, far within the 1 mm
  // tolerance; a stiffness of 1e5 N/m needs 20 mm.
  auto with_stop = [](const std::string& stiffness) {
    return run_text(hanging_load(stiffness, "{t_end: 3 s}"));
  };
  const Outcome stiff = with_stop("1e8 N/m");
  EXPECT_TRUE(stiff.error.empty()) << stiff.error;
  EXPECT_TRUE(stiff.statistics.violations.empty()) << stiff.warnings.front();
  const Outcome soft = with_stop("1e5 N/m");
  ASSERT_EQ(soft.statistics.violations.size(), 1u) << soft.error;
  EXPECT_EQ(soft.statistics.violations.front().subject, "z");
  EXPECT_LT(soft.statistics.violations.front().worst_value, -0.05 - 1e-3);
}

std::string throwing_model(const std::string& what, const std::string& where) {
  return R"(
components:
  supply: {type: hydraulic.pressure_source, pressure: 10 bar}
  orifice: {type: hydraulic.turbulent_orifice, diameter: 1 mm}
  volume: {type: plugintest.throwing, throw: )" +
         what + ", where: " + where + R"(, at: 0.25 s}
connections:
  - [supply.a, orifice.a]
  - [orifice.b, volume.a]
simulation: {t_end: 1 s}
)";
}

// The time in "... at t = 0.308865565 s ..." after `after`; NaN without one.
double time_after(const std::string& text, const std::string& after) {
  const auto at = text.find(after);
  return at == std::string::npos ? std::nan("") : std::stod(text.substr(at + after.size()));
}

TEST(ComponentExceptions, WhateverAResidualThrowsIsALocatedSimulationError) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"int", "it threw something that is not a std::exception"},
      {"runtime_error", "the plugin's table has no entry for this state"},
      {"bad_alloc", "out of memory (std::bad_alloc)"}};
  for (const auto& [what, message] : cases) {
    const Outcome outcome = run_text(throwing_model(what, "residual"));
    EXPECT_TRUE(contains(outcome.error, message)) << what << ": " << outcome.error;
    // IDA evaluates residuals beyond its last step; the one that threw is at or after 0.25 s.
    const double thrown_at = time_after(
        outcome.error, "component 'volume' (plugintest.throwing) failed in its residual at t = ");
    EXPECT_GE(thrown_at, 0.25) << outcome.error;
    EXPECT_LT(thrown_at, 0.5) << outcome.error;
    EXPECT_LE(time_after(outcome.error, "the last accepted step was at t = "), thrown_at);
  }
}

TEST(ComponentExceptions, ASampleHandlerThatThrowsIsNamedToo) {
  const Outcome outcome = run_text(throwing_model("int", "sample"));
  EXPECT_TRUE(contains(outcome.error,
                       "component 'volume' (plugintest.throwing) failed in its sample handler at "
                       "t = 0.25"))
      << outcome.error;
}

TEST(ComponentExceptions, AThrowDuringTheStaticEquilibriumSolveDoesNotCrossKinsol) {
  std::string text = throwing_model("runtime_error", "residual");
  text.replace(text.find("at: 0.25 s"), 10, "at: 0 s");
  text.replace(text.find("t_end: 1 s"), 10, "t_end: 1 s, start: equilibrium");
  const Outcome outcome = run_text(text);
  EXPECT_TRUE(contains(outcome.error, "static equilibrium: component 'volume'")) << outcome.error;
}

TEST(NonFiniteValues, ANonFiniteJacobianEntryNamesItsComponentAndEntry) {
  const Outcome outcome = run_text(R"(
components:
  volume: {type: test.root_law_volume}
  leak: {type: hydraulic.orifice, diameter: 1 mm}
  tank: {type: hydraulic.tank}
connections:
  - [volume.a, leak.a]
  - [leak.b, tank.a]
simulation: {t_end: 1 s}
)");
  for (const char* part : {"non-finite Jacobian entry", "component 'volume'",
                           "d(balance of pressure at volume.a, leak.a)/d(pressure at volume.a, "
                           "leak.a)"}) {
    EXPECT_TRUE(contains(outcome.error, part)) << part << " in " << outcome.error;
  }
}

const char* const kOscillator = R"(
components:
  ground: {type: translational.ground}
  spring: {type: translational.spring, stiffness: 40 N/m}
  mass: {type: translational.mass, mass: 1 kg, v0: 1 m/s}
connections:
  - [ground.p, spring.a]
  - [spring.b, mass.p]
)";

TEST(Failures, ARunTooLongForItsOutputIntervalSaysWhatItWouldTake) {
  // 1e10 s of a 1 Hz oscillator, recorded every 2e7 s: each interval needs some 1e8 steps.
  const Outcome outcome = run_text(std::string(kOscillator) + "simulation: {t_end: 1e10 s}\n");
  EXPECT_TRUE(contains(outcome.error, "one output interval (2e+07 s) takes about"))
      << outcome.error;
  EXPECT_FALSE(contains(outcome.error, "far stiffer than intended")) << outcome.error;
}

TEST(Failures, TimesBeyondWhatADoubleResolvesSaySo) {
  const Outcome outcome = run_text(std::string(kOscillator) +
                                   "simulation: {t_start: 1e13 s, t_end: 1.00000000000001e13 s}\n");
  EXPECT_TRUE(contains(outcome.error, "a double resolves time only to about")) << outcome.error;
}

TEST(Failures, AStaticEquilibriumNamesTheDegreeOfFreedomNothingHolds) {
  // The second mass hangs from the first through a damper only: at rest nothing carries it.
  const Outcome outcome = run_text(R"(
components:
  ground: {type: translational.ground}
  spring: {type: translational.spring, stiffness: 1000 N/m}
  upper: {type: translational.mass, mass: 1 kg, gravity: true}
  damper: {type: translational.damper, damping: 10 N*s/m}
  lower: {type: translational.mass, mass: 2 kg, gravity: true}
connections:
  - [ground.p, spring.a]
  - [spring.b, upper.p, damper.a]
  - [damper.b, lower.p]
simulation: {t_end: 1 s, start: equilibrium}
)");
  EXPECT_TRUE(contains(outcome.error,
                       "nothing the solve may change balances 'velocity at "
                       "damper.b, lower.p'"))
      << outcome.error;
}

TEST(Failures, ASettleEndingOnAnEndStopSaysSo) {
  const Outcome outcome = run_text(hanging_load("1e8 N/m", "{t_end: 0.1 s, start: settle}"));
  EXPECT_TRUE(outcome.error.empty()) << outcome.error;
  ASSERT_FALSE(outcome.warnings.empty());
  EXPECT_TRUE(contains(outcome.warnings.front(),
                       "component 'cylinder' (hydraulic.cylinder) rests at the limit of its range "
                       "after `start: settle`: z = -0.05"))
      << outcome.warnings.front();
}

}  // namespace
}  // namespace hpsim

namespace hpsim {
namespace {

// The stages that run before the first step poll for SIGINT and SIGTERM too.
TEST(Interruption, StopsTheStaticEquilibriumSolveAndTheSettle) {
  for (const char* start : {"equilibrium", "settle"}) {
    const Model model = load_model_from_string(std::string(R"(
components:
  ground: {type: translational.ground}
  spring: {type: translational.spring, stiffness: 1000 N/m}
  mass: {type: translational.mass, mass: 1 kg, gravity: true}
connections:
  - [ground.p, spring.a]
  - [spring.b, mass.p]
simulation: {t_end: 1 s, start: )") + start + "}\n",
                                               "interrupted.yaml");
    System system(model);
    MemoryRecorder recorder;
    request_interruption(SIGTERM);
    EXPECT_THROW(simulate(system, model.settings, recorder), InterruptedError) << start;
    clear_interruption();
  }
}

}  // namespace
}  // namespace hpsim
