// Every kind of netlist error is a ModelError that names the exact file:line:column of
// the offending YAML node and says what is wrong. Netlists start right after R"( so
// that line 1 is the first line of the text; columns are 1-based.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "framework/netlist/netlist.hpp"
#include "framework/io/recorder.hpp"
#include "framework/assembly/system.hpp"
#include "solvers/simulator.hpp"

namespace hpsim {
namespace {

// The what() of the ModelError that loading `text` throws ("" and a failure if none).
std::string load_error(const std::string& text, const LoadOptions& options = {}) {
  try {
    load_model_from_string(text, "net.yaml", options);
  } catch (const ModelError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no ModelError for:\n" << text;
  return "";
}

// Checks the message starts with `location` and contains every one of `words`.
void expect_error(const std::string& text, const std::string& location,
                  const std::vector<std::string>& words, const LoadOptions& options = {}) {
  const std::string message = load_error(text, options);
  EXPECT_EQ(message.rfind(location + ": ", 0), 0u) << "expected at " << location << ": " << message;
  for (const std::string& word : words) {
    EXPECT_NE(message.find(word), std::string::npos) << "no '" << word << "' in: " << message;
  }
}

LoadOptions with_set(const std::string& name, const std::string& value) {
  LoadOptions options;
  options.overrides.emplace_back(name, value);
  return options;
}

// A valid mass on ground, to which the tests append or into which they substitute.
constexpr const char* kMassOnGround = R"(parameters: {m: 1 kg}
components:
  ground: {type: translational.ground}
  body: {type: translational.mass, mass: $m}
connections:
  - [ground.p, body.p]
)";

TEST(LoaderErrors, UnknownComponentType) {
  expect_error(R"(components:
  body: {type: translational.nosuch}
)",
               "net.yaml:2:16",
               {"component 'body'", "unknown component type 'translational.nosuch'"});
}

TEST(LoaderErrors, UnknownParameter) {
  expect_error(
      R"(components:
  body: {type: translational.mass, mass: 1 kg, colour: red}
)",
      "net.yaml:2:48",
      {"component 'body' (translational.mass)", "unknown parameter 'colour'", "mass, gravity"});
}

TEST(LoaderErrors, MissingRequiredParameter) {
  // Located at the component's entry, where the parameter should have been.
  expect_error(R"(components:
  ground: {type: translational.ground}
  body: {type: translational.mass, x0: 1 m}
)",
               "net.yaml:3:9", {"component 'body'", "missing required parameter 'mass'", "kg"});
  // A misspelt name is named as well.
  expect_error(R"(components:
  body: {type: translational.mass, mas: 1 kg}
)",
               "net.yaml:2:9",
               {"missing required parameter 'mass'", "unknown parameters: 'mas' at net.yaml:2:36"});
}

TEST(LoaderErrors, ValueOutOfBounds) {
  expect_error(R"(components:
  body: {type: translational.mass, mass: -3 kg}
)",
               "net.yaml:2:42", {"component 'body'", "parameter 'mass'", "-3 kg", "> 0"});
}

TEST(LoaderErrors, PhysicalBoundsAcrossParameters) {
  // Bounds that tie parameters together, each named with what it needs.
  expect_error(R"(components:
  c: {type: hydraulic.cylinder, piston_diameter: 60 mm, rod_diameter: 30 mm, stroke: 0.2 m, z0: 0.15 m}
)",
               "net.yaml:2:97", {"component 'c'", "parameter 'z0'", "within the stroke"});
  expect_error(R"(components:
  body: {type: vehicle.rigid_body, mass: 1 kg, inertia_xx: 1 kg*m^2, inertia_yy: 1 kg*m^2,
         inertia_zz: 1 kg*m^2, inertia_xz: 2 kg*m^2, points_x: [0], points_y: [0], points_z: [0]}
)",
               "net.yaml:3:44", {"parameter 'inertia_xz'", "positive definite"});
  expect_error(R"(components:
  road: {type: vehicle.road, kind: sine, delay: -1 s}
)",
               "net.yaml:2:49", {"parameter 'delay'", ">= 0"});
  expect_error(R"(components:
  v: {type: hydraulic.check_valve, law: orifice, cracking_pressure: 5 bar, saturation_pressure: 4 bar, diameter: 3 mm}
)",
               "net.yaml:2:97",
               {"component 'v'", "parameter 'saturation_pressure'", "above the cracking pressure"});
  EXPECT_EQ(load_error(R"(components:
  v: {type: hydraulic.check_valve, law: orifice, cracking_pressure: 5 bar, saturation_pressure: 4 bar, diameter: 3 mm}
)")
                .find("unknown parameters"),
            std::string::npos)
      << "the law-dependent parameters are known";
  expect_error(R"(components:
  a: {type: hydraulic.accumulator, volume: 1 L, precharge: 50 bar, gamma: 0.9}
)",
               "net.yaml:2:75", {"parameter 'gamma'", "in [1, 1.67]"});
  expect_error(R"(components:
  o: {type: hydraulic.orifice, diameter: 1 mm, cq_max: 1.2}
)",
               "net.yaml:2:56", {"parameter 'cq_max'", "in (0, 1]"});
}

TEST(LoaderErrors, UnknownUnit) {
  // The column is that of the unit inside the value; inside the quotes when quoted.
  expect_error(R"(components:
  body: {type: translational.mass, mass: 5 xyz}
)",
               "net.yaml:2:44", {"parameter 'mass'", "unknown unit 'xyz'"});
  expect_error(R"(components:
  body: {type: translational.mass, mass: "5 xyz"}
)",
               "net.yaml:2:45", {"parameter 'mass'", "unknown unit 'xyz'"});
}

TEST(LoaderErrors, WrongDimensionUnit) {
  expect_error(R"(components:
  body:
    type: translational.mass
    mass: 5 m
)",
               "net.yaml:4:11", {"component 'body'", "parameter 'mass'", "dimension m", "kg"});
}

TEST(LoaderErrors, UnknownPort) {
  expect_error(std::string(kMassOnGround) + "  - [body.q, ground.q]\n", "net.yaml:7:6",
               {"component 'body' (translational.mass)", "no port 'q'", "ports: p"});
}

TEST(LoaderErrors, PortUsedInTwoNets) {
  expect_error(R"(components:
  ground: {type: translational.ground}
  body: {type: translational.mass, mass: 1 kg}
  spring: {type: translational.spring, stiffness: 10 N/m}
connections:
  - [ground.p, body.p]
  - [spring.a, body.p]
)",
               "net.yaml:7:16", {"port 'body.p'", "two nets", "net.yaml:6:16"});
  expect_error(std::string(kMassOnGround) + "  - [ground.p, body.p]\n", "net.yaml:7:6",
               {"port 'ground.p'", "two nets", "net.yaml:6:6"});
}

TEST(LoaderErrors, PortListedTwiceInOneNet) {
  expect_error(R"(components:
  body: {type: translational.mass, mass: 1 kg}
  ground: {type: translational.ground}
connections:
  - [ground.p, body.p, body.p]
)",
               "net.yaml:5:24", {"port 'body.p'", "listed twice in one net", "net.yaml:5:16"});
}

TEST(LoaderErrors, DomainMismatchInANet) {
  expect_error(R"(components:
  chamber: {type: hydraulic.volume, volume: 1 L}
  body: {type: translational.mass, mass: 1 kg}
connections:
  - [chamber.a, body.p]
)",
               "net.yaml:5:17",
               {"domain mismatch", "'body.p' is translational", "'chamber.a' is hydraulic"});
}

TEST(LoaderErrors, TwoImposersOnOneNet) {
  expect_error(R"(components:
  high: {type: hydraulic.pressure_source, pressure: 100 bar}
  low: {type: hydraulic.pressure_source, pressure: 2 bar}
  chamber: {type: hydraulic.volume, volume: 1 L}
connections:
  - [high.a, chamber.a, low.a]
)",
               "net.yaml:6:25", {"two components impose the pressure", "'high.a'", "'low.a'"});
}

TEST(LoaderErrors, SignalInputWithoutDriver) {
  // Located at the component that owns the input.
  expect_error(R"(components:
  body: {type: translational.mass, mass: 1 kg}
  push: {type: translational.force}
connections:
  - [push.p, body.p]
)",
               "net.yaml:3:3", {"signal input 'push.u' has no driver"});
}

TEST(LoaderErrors, SignalNetWithTwoDrivers) {
  expect_error(R"(components:
  one: {type: signal.constant, value: 1}
  two: {type: signal.constant, value: 2}
  sum: {type: signal.integrator}
connections:
  - [one.y, sum.u, two.y]
)",
               "net.yaml:6:20", {"signal net has two drivers", "'one.y'", "'two.y'"});
}

TEST(LoaderErrors, SignalNetWithoutDriver) {
  expect_error(R"(components:
  a: {type: signal.integrator}
  b: {type: signal.integrator}
connections:
  - [a.u, b.u]
)",
               "net.yaml:5:5", {"signal net of 'a.u' has no driver"});
}

TEST(LoaderErrors, DuplicateComponentName) {
  expect_error(R"(components:
  body: {type: translational.mass, mass: 1 kg}
  body: {type: translational.mass, mass: 2 kg}
)",
               "net.yaml:3:3", {"duplicate name 'body'", "net.yaml:2:3"});
}

TEST(LoaderErrors, DuplicateOutputName) {
  expect_error(std::string(kMassOnGround) + "outputs: {x: body.x, x: body.v}\n", "net.yaml:7:22",
               {"outputs", "duplicate name 'x'", "net.yaml:7:11"});
  expect_error(std::string(kMassOnGround) + "outputs: [body.x, body.v, body.x]\n", "net.yaml:7:27",
               {"duplicate output name 'body.x'"});
}

TEST(LoaderErrors, MalformedYaml) {
  expect_error(R"(components:
  body: {type: translational.mass, mass: [1 kg}
)",
               "net.yaml:2:47", {"malformed YAML"});
}

TEST(LoaderErrors, UnknownTopLevelKey) {
  expect_error(std::string(kMassOnGround) + "simulaton: {t_end: 1 s}\n", "net.yaml:7:1",
               {"unknown top-level key 'simulaton'", "simulation"});
}

TEST(LoaderErrors, UnknownSimulationSetting) {
  expect_error(std::string(kMassOnGround) + "simulation: {t_end: 1 s, tend: 2 s}\n",
               "net.yaml:7:26", {"unknown simulation setting 'tend'", "t_end"});
}

TEST(LoaderErrors, EndTimeBeforeStartTime) {
  expect_error(std::string(kMassOnGround) + "simulation: {t_start: 2 s, t_end: 1 s}\n",
               "net.yaml:7:35", {"t_end (1 s) must be after t_start (2 s)"});
  LoadOptions options;
  options.t_end = -1.0;
  expect_error(kMassOnGround, "--t-end -1 s", {"t_end (-1 s) must be after t_start (0 s)"},
               options);
}

TEST(LoaderErrors, UnknownParameterInExpression) {
  expect_error(R"(components:
  body: {type: translational.mass, mass: 2*$mass}
)",
               "net.yaml:2:44", {"parameter 'mass'", "unknown parameter '$mass'", "'2*$mass'"});
  // Also in a model parameter that nothing uses.
  expect_error(R"(parameters:
  unused: 3*$nosuch
components:
  body: {type: translational.mass, mass: 1 kg}
)",
               "net.yaml:2:13", {"parameter 'unused'", "unknown parameter '$nosuch'"});
}

TEST(LoaderErrors, ParameterCycle) {
  expect_error(R"(parameters:
  a: 2*$b
  b: $a + 1 kg
components:
  body: {type: translational.mass, mass: $a}
)",
               "net.yaml:2:6", {"parameter 'a' depends on itself", "$a -> $b -> $a"});
}

TEST(LoaderErrors, DimensionErrorInExpression) {
  // Located at the operator that cannot combine the two dimensions.
  expect_error(R"(components:
  body: {type: translational.mass, mass: 1 m + 1 s}
)",
               "net.yaml:2:46", {"parameter 'mass'", "cannot add", "'1 m + 1 s'"});
}

TEST(LoaderErrors, OverrideOfUnknownModelParameter) {
  expect_error(kMassOnGround, "--set mass=2 kg", {"no parameter 'mass'"}, with_set("mass", "2 kg"));
}

TEST(LoaderErrors, OverrideOfUnknownComponent) {
  expect_error(kMassOnGround, "--set wheel.mass=2 kg", {"no component 'wheel'"},
               with_set("wheel.mass", "2 kg"));
}

TEST(LoaderErrors, OverrideOfUnknownComponentParameter) {
  expect_error(kMassOnGround, "--set body.colour=red",
               {"component 'body' (translational.mass)", "no parameter 'colour'", "mass, gravity"},
               with_set("body.colour", "red"));
}

TEST(LoaderErrors, BadOverrideValues) {
  // A bad value in a --set is located at the --set ...
  expect_error(kMassOnGround, "--set body.mass=5 m", {"parameter 'mass'", "dimension m", "kg"},
               with_set("body.mass", "5 m"));
  expect_error(kMassOnGround, "--set body.mass=-1 kg", {"parameter 'mass'", "> 0"},
               with_set("body.mass", "-1 kg"));
  expect_error(kMassOnGround, "--set m=2 xyz", {"parameter 'm'", "unknown unit 'xyz'"},
               with_set("m", "2 xyz"));
  // ... and one that is only wrong where the netlist uses it names the --set.
  expect_error(kMassOnGround, "net.yaml:4:42", {"parameter 'mass'", "> 0", "(with --set m=-2 kg)"},
               with_set("m", "-2 kg"));
}

// A pressure source and a volume whose values are expressions of model parameters.
constexpr const char* kExpressions = R"(parameters:
  half: 25 bar
  supply: 2*$half
  litre: 1 L
fluid: {density: 850 kg/m^3, bulk_modulus: 1.5 GPa}
components:
  source: {type: hydraulic.pressure_source, pressure: $supply}
  orifice: {type: hydraulic.turbulent_orifice, diameter: 0.5 mm}
  chamber: {type: hydraulic.volume, volume: "0.5 * 2*$litre", p0: ($half - 24 bar) / 1}
connections:
  - [source.a, orifice.a]
  - [orifice.b, chamber.a]
outputs: {p_supply: source.a, mass: chamber.mass}
simulation: {t_end: 1 ms, output_interval: 1 ms}
)";

// The values at t = 0 of the outputs of `model`.
std::vector<double> initial_outputs_of(const Model& model) {
  System system(model);
  MemoryRecorder recorder;
  simulate(system, model.settings, recorder);
  if (recorder.times.empty() || recorder.times.front() != 0.0) {
    ADD_FAILURE() << "no output row at t = 0";
    return std::vector<double>(model.outputs.size(), NAN);
  }
  return recorder.rows.front();
}

std::vector<double> initial_outputs(const std::string& text, const LoadOptions& options = {}) {
  return initial_outputs_of(load_model_from_string(text, "net.yaml", options));
}

TEST(LoaderValid, ExpressionsAndUnitsGiveSiValues) {
  const std::vector<double> values = initial_outputs(kExpressions);
  EXPECT_DOUBLE_EQ(values[0], 50e5);  // 2 * 25 bar
  // rho0 V (1 + (p0 - p_atm) / B) with V = 1e-3 m^3 and p0 = 1 bar.
  EXPECT_DOUBLE_EQ(values[1], 850.0 * 1e-3 * (1.0 + (1e5 - 101325.0) / 1.5e9));
  // An override of a parameter reaches the parameters that depend on it.
  EXPECT_DOUBLE_EQ(initial_outputs(kExpressions, with_set("half", "30 bar"))[0], 60e5);
}

TEST(LoaderValid, OrificeFillLoadsWithASupplyOverride) {
  const std::string path = std::string(HPSIM_SOURCE_DIR) + "/models/basics/orifice_fill.yaml";
  const Model model = load_model(path, with_set("supply", "50 bar"));
  EXPECT_EQ(model.components.size(), 3u);
  EXPECT_EQ(model.nets.size(), 2u);
  EXPECT_EQ(model.outputs.size(), 4u);
  EXPECT_DOUBLE_EQ(model.settings.t_end, 0.5);
  const System system(model);
  EXPECT_EQ(system.num_nets(), 2);
  // The initial flow goes as sqrt(p_supply - p0): compare it with the netlist's 100 bar.
  LoadOptions short_run = with_set("supply", "50 bar");
  short_run.t_end = 1e-3;
  const Model fifty = load_model(path, short_run);
  EXPECT_DOUBLE_EQ(fifty.settings.t_end, 1e-3);
  short_run.overrides.clear();
  const Model hundred = load_model(path, short_run);
  const double flow_50 = initial_outputs_of(fifty)[1];
  const double flow_100 = initial_outputs_of(hundred)[1];
  EXPECT_GT(flow_100, 0.0);
  EXPECT_NEAR(flow_50 / flow_100, std::sqrt(49.0 / 99.0), 1e-6);
}

}  // namespace
}  // namespace hpsim
