// The hydraulic library against closed forms and invariants.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/describe.hpp"
#include "framework/core/testing.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "tests/load_errors.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

using Result = testing::SimulationRun;

Result simulate_text(const std::string& text) {
  return testing::simulate_text(text, "hydraulic.yaml");
}

constexpr double kRho = 850.0;

// ---- orifice: flow-number law ----

double orifice_flow(double dp, double d, double cq_max, double lambda_crit, double nu, double rho) {
  const double area = std::numbers::pi / 4.0 * d * d;
  const double speed = std::sqrt(2.0 * std::fabs(dp) / rho);
  const double lambda = d * speed / nu;
  return cq_max * std::tanh(2.0 * lambda / lambda_crit) * area * speed * (dp < 0 ? -1.0 : 1.0);
}

TEST(Orifice, SteadyFlowCurveFollowsTheFlowNumberLaw) {
  // Pure liquid so that rho is constant enough to compare with the textbook law.
  Fluid oil;
  oil.air_fraction = 0.0;
  oil.bulk_modulus = 1e15;
  ComponentHarness orifice("hydraulic.orifice", {{"diameter", "2 mm"}}, oil);
  const int a = orifice.port_slot("a");
  const int b = orifice.port_slot("b");
  for (double dp : {-5e6, -1e5, -100.0, -1.0, 0.1, 10.0, 1e3, 1e5, 2e6, 1e7}) {
    orifice.y[a] = 5e6 + dp;
    orifice.y[b] = 5e6;
    const double expected = orifice_flow(dp, 2e-3, 0.7, 1000.0, 32e-6, kRho);
    EXPECT_NEAR(orifice.observable("flow"), expected, 1e-8 * std::fabs(expected) + 1e-18) << dp;
  }
  // High flow number (lambda ~ 3000 = 3 lambda_crit): turbulent, Cq = Cq_max to 1e-5.
  orifice.y[a] = 5e6 + 1e6;
  const double turbulent = 0.7 * std::numbers::pi * 1e-6 * std::sqrt(2.0 * 1e6 / kRho);
  EXPECT_NEAR(orifice.observable("flow"), turbulent, 2e-5 * turbulent);
}

TEST(Orifice, LaminarNearZeroAndContinuousThroughIt) {
  ComponentHarness orifice("hydraulic.orifice", {{"diameter", "1 mm"}});
  const int a = orifice.port_slot("a");
  const int b = orifice.port_slot("b");
  orifice.y[b] = 2e5;
  auto flow_at = [&](double dp) {
    orifice.y[a] = 2e5 + dp;
    return orifice.observable("flow");
  };
  // Linear (laminar) near dp = 0: q/dp is the same for 1e-3 Pa and 1e-1 Pa, and odd.
  const double slope = flow_at(1e-3) / 1e-3;
  EXPECT_NEAR(flow_at(1e-1) / 1e-1, slope, 1e-6 * slope);
  EXPECT_NEAR(flow_at(-1e-1), -flow_at(1e-1), 1e-15);
  EXPECT_EQ(flow_at(0.0), 0.0);
  // The Jacobian at exactly dp = 0 is finite and equals that slope.
  orifice.y[a] = orifice.y[b];
  const Eigen::MatrixXd jacobian = orifice.jacobian(0.0);
  EXPECT_TRUE(jacobian.allFinite());
  EXPECT_NEAR(jacobian(0, 0), slope, 1e-4 * slope);
}

// ---- turbulent orifice ----

TEST(TurbulentOrifice, KeepsItsConstantDensityAtEveryPressure) {
  // q = Cq A sqrt(2/rho) dp / (dp^2 + dp_t^2)^(1/4) with rho = density whatever the
  // pressure level (the textbook orifice; hydraulic.orifice takes rho(p)).
  Fluid oil;
  oil.bulk_modulus = 1e9;
  ComponentHarness orifice("hydraulic.turbulent_orifice", {{"diameter", "1 mm"}}, oil);
  const int a = orifice.port_slot("a");
  const int b = orifice.port_slot("b");
  const double cq_area = 0.7 * std::numbers::pi / 4.0 * 1e-6;
  for (double level : {2e5, 300e5}) {
    orifice.y[b] = level;
    for (double dp : {-50e5, -10.0, 0.0, 100.0, 1e4, 20e5}) {
      orifice.y[a] = level + dp;
      const double expected = cq_area * std::sqrt(2.0 / kRho) * dp / std::pow(dp * dp + 1e6, 0.25);
      EXPECT_NEAR(orifice.observable("flow"), expected, 1e-14 * std::fabs(expected)) << dp;
    }
  }
}

// ---- parameter errors ----

using testing::expect_load_error;

TEST(HydraulicErrors, NewOptionsNameTheirComponentParameterAndWhatIsExpected) {
  expect_load_error(
      R"(components:
  c: {type: hydraulic.chamber, volume: 1 L, formulation: volumetric}
)",
      "net.yaml:2:58",
      {"component 'c'", "parameter 'formulation'", "'volumetric' is not one of: mass, volume"});
  expect_load_error(R"(components:
  c: {type: hydraulic.cylinder, piston_diameter: 60 mm, rod_diameter: 30 mm, stroke: 0.2 m, formulation: 2}
)",
                    "net.yaml:2:106", {"component 'c'", "parameter 'formulation'", "mass, volume"});
  expect_load_error(R"(components:
  r: {type: hydraulic.laminar_orifice}
)",
                    "net.yaml:2:6", {"component 'r'", "missing required parameter 'conductance'"});
  expect_load_error(R"(components:
  r: {type: hydraulic.laminar_orifice, conductance: -1 L/min/bar}
)",
                    "net.yaml:2:53", {"component 'r'", "parameter 'conductance'", "> 0"});
  expect_load_error(R"(components:
  r: {type: hydraulic.laminar_orifice, conductance: 1 L/min}
)",
                    "net.yaml:2:53", {"parameter 'conductance'", "dimension"});
  expect_load_error(R"(components:
  a: {type: hydraulic.accumulator, volume: 1 L, precharge: 50 bar, inlet_laminar_resistance: -5}
)",
                    "net.yaml:2:94",
                    {"component 'a'", "parameter 'inlet_laminar_resistance'", ">= 0"});
  expect_load_error(R"(components:
  a: {type: hydraulic.accumulator, volume: 1 L, precharge: 50 bar, inlet_turbulent_resistance: 1 bar}
)",
                    "net.yaml:2:96", {"parameter 'inlet_turbulent_resistance'", "dimension"});
  expect_load_error(R"(components:
  v: {type: hydraulic.check_valve, law: orifice, cracking_pressure: 5 bar, saturation_pressure: 6 bar, diameter: 3 mm, transition_pressure: 0.6 bar}
)",
                    "net.yaml:2:141",
                    {"component 'v'", "parameter 'transition_pressure'", "at most half"});
}

// ---- check valve ----

TEST(CheckValve, NoFlowUpToCrackingAndTheGradientLawAboveTheCorner) {
  // q = grad (dp - p_crack) (paper Eq. 11) from p_crack + transition_pressure (1 kPa) on,
  // exactly 0 up to p_crack, and in between a corner that is continuous with its slope.
  ComponentHarness valve("hydraulic.check_valve",
                         {{"cracking_pressure", "0.5 MPa"}, {"gradient", "1 L/min/bar"}});
  const int a = valve.port_slot("a");
  const int b = valve.port_slot("b");
  valve.y[b] = 7e6;
  auto flow_at = [&](double dp) {
    valve.y[a] = 7e6 + dp;
    return valve.observable("flow");
  };
  const double gradient = 1e-3 / 60.0 / 1e5;  // 1 L/min/bar in m^3/(s Pa)
  for (double dp : {-2e6, 0.0, 4.9e5, 4.9999e5, 5e5}) EXPECT_EQ(flow_at(dp), 0.0) << dp;
  for (double dp : {5.01e5, 5.1e5, 1e6, 3e6}) {
    EXPECT_NEAR(flow_at(dp), gradient * (dp - 5e5), 1e-9 * gradient * (dp - 5e5)) << dp;
  }
  // The corner: q rises monotonically from 0 to the line, and its slope is continuous at
  // both ends (one-sided difference quotients over 1 Pa agree to first order).
  double previous = 0.0;
  for (double dp = 5e5; dp <= 5.01e5; dp += 50.0) {
    EXPECT_GE(flow_at(dp), previous) << dp;
    previous = flow_at(dp);
  }
  auto slope_at = [&](double dp, double h) { return (flow_at(dp + h) - flow_at(dp)) / h; };
  EXPECT_NEAR(slope_at(5e5, 1.0), 0.0, 1e-2 * gradient);
  EXPECT_NEAR(slope_at(5.01e5, -1.0), gradient, 1e-2 * gradient);
  EXPECT_NEAR(slope_at(5.01e5, 1.0), gradient, 1e-6 * gradient);
}

TEST(CheckValve, OrificeLawOpensLinearlyBetweenCrackingAndSaturation) {
  // xv = (dp - p_crack)/(p_sat - p_crack) exactly between the corners (1 kPa wide, inside
  // the opening range), 0 up to cracking and 1 from saturation on.
  Fluid oil;
  oil.air_fraction = 0.0;
  oil.bulk_modulus = 1e15;
  ComponentHarness valve("hydraulic.check_valve",
                         {{"law", "orifice"},
                          {"cracking_pressure", "0.5 MPa"},
                          {"saturation_pressure", "1.5 MPa"},
                          {"diameter", "4 mm"}},
                         oil);
  const int a = valve.port_slot("a");
  valve.y[valve.port_slot("b")] = 1e6;
  const double full_area = std::numbers::pi / 4.0 * 16e-6;
  for (double dp : {0.5011e6, 0.75e6, 1.0e6, 1.25e6, 1.4989e6, 1.5e6, 3e6}) {
    valve.y[a] = 1e6 + dp;
    const double opening = std::min(1.0, (dp - 0.5e6) / 1e6);
    EXPECT_NEAR(valve.observable("opening"), opening, 1e-12) << dp;
    const double expected = 0.7 * opening * full_area * std::sqrt(2.0 * dp / kRho);
    EXPECT_NEAR(valve.observable("flow"), expected, 1e-8 * expected) << dp;
  }
  for (double dp : {0.4e6, 0.5e6}) {
    valve.y[a] = 1e6 + dp;
    EXPECT_EQ(valve.observable("flow"), 0.0) << dp;
  }
  // Through the corners the opening rises monotonically and never passes 1.
  double previous = 0.0;
  for (double dp = 0.5e6; dp <= 1.5e6; dp += 100.0) {
    valve.y[a] = 1e6 + dp;
    const double opening = valve.observable("opening");
    EXPECT_GE(opening, previous) << dp;
    EXPECT_LE(opening, 1.0) << dp;
    previous = opening;
  }
}

TEST(CheckValve, HysteresisOpensAtCrackingAndClosesBelowIt) {
  // dp = 5.1 bar + 3 bar sin(2 pi t): open from the start (dp > 5 bar), closes when dp
  // falls through 4 bar, opens again when it rises through 5 bar.
  const Result run = simulate_text(R"(
components:
  wave: {type: signal.sine, amplitude: 3e5, frequency: 1 Hz, offset: 5.2e5}
  source: {type: hydraulic.pressure_source, pressure: 5 bar}
  valve: {type: hydraulic.check_valve, cracking_pressure: 5 bar, hysteresis: 1 bar,
          gradient: 1 L/min/bar}
  tank: {type: hydraulic.pressure_source, pressure: 0.1 bar}
connections:
  - [wave.y, source.p_set]
  - [source.a, valve.a]
  - [valve.b, tank.a]
outputs: {flow: valve.flow, dp: valve.dp}
simulation: {t_end: 2 s, output_interval: 1 ms, rtol: 1e-8}
)");
  const auto flow = run.column("flow");
  const auto dp = run.column("dp");
  int flowing_below_cracking = 0;
  for (std::size_t i = 1; i < flow.size(); ++i) {
    const bool falling = dp[i] < dp[i - 1];
    if (flow[i] > 0 && dp[i] < 5e5) {
      ++flowing_below_cracking;
      EXPECT_TRUE(falling) << "open below cracking only on the falling side, t = "
                           << run.recorder.times[i];
      EXPECT_GT(dp[i], 4e5 - 1e3);
    }
    if (flow[i] == 0 && dp[i] > 5e5 + 1e3) {
      EXPECT_FALSE(falling) << run.recorder.times[i];
    }
  }
  EXPECT_GT(flowing_below_cracking, 50);
  EXPECT_EQ(run.statistics.zero_crossing_events, 4);
}

// ---- chamber ----

TEST(Chamber, PressureRiseUnderConstantInflow) {
  // Pure liquid: rho = rho0 exp((p - pa)/E), so rho(p) V = rho(p0) V + rho0 q t gives
  // p(t) = pa + E ln(exp((p0 - pa)/E) + q t / V).
  const Result run = simulate_text(R"(
fluid: {air_fraction: 0, bulk_modulus: 1.5 GPa}
components:
  pump: {type: hydraulic.flow_source, flow: 1 L/min}
  chamber: {type: hydraulic.chamber, volume: 2 L, p0: 10 bar}
connections:
  - [pump.a, chamber.a]
outputs: {p: chamber.p, mass: chamber.mass}
simulation: {t_end: 1 s, output_interval: 10 ms, rtol: 1e-9, atol: 1e-10}
)");
  const double pa = 101325.0, bulk = 1.5e9, q = 1e-3 / 60.0, volume = 2e-3;
  const auto p = run.column("p");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double t = run.recorder.times[i];
    const double expected = pa + bulk * std::log(std::exp((10e5 - pa) / bulk) + q * t / volume);
    EXPECT_NEAR(p[i], expected, 1e-6 * (expected - 10e5) + 1.0) << t;
    // The mass formulation stores exactly what flowed in: rho0 q t.
    EXPECT_NEAR(run.column("mass")[i] - run.column("mass")[0], kRho * q * t, 1e-8 * kRho * q) << t;
  }
  EXPECT_GT(p.back() - p.front(), 1e7);  // 12.5 MPa rise: not a vacuous check
}

TEST(Chamber, EntrainedAirSoftensTheFluidAtLowPressure) {
  ComponentHarness chamber("hydraulic.chamber", {{"volume", "1 L"}});
  const int a = chamber.port_slot("a");
  chamber.y[a] = 101325.0;
  const double at_atmosphere = chamber.observable("bulk_modulus");
  chamber.y[a] = 10e6;
  const double at_100_bar = chamber.observable("bulk_modulus");
  // 0.5 % air: E(1 atm) = (1 + alpha) / (1/E_l + alpha/p) ~ 2e7 Pa; near E_l at 100 bar.
  EXPECT_NEAR(at_atmosphere, 1.005 / (1.0 / 1.5e9 + 0.005 / 101325.0), 1e-3 * at_atmosphere);
  EXPECT_GT(at_100_bar, 0.9 * 1.5e9);
  // Pulled below the vapour pressure the fluid turns very compliant (about 1e-4 of E_l)
  // instead of sustaining tension: the pressure cannot run away negative.
  chamber.y[a] = -1e5;
  EXPECT_GT(chamber.observable("bulk_modulus"), 0.0);
  EXPECT_LT(chamber.observable("bulk_modulus"), 1e-4 * 1.5e9);
}

TEST(Chamber, VolumeFormulationRisesAsBetaOverVTimesTheInflow) {
  // formulation volume: dp/dt = beta/V q; with no air beta = E_l is constant, so
  // p(t) = p0 + beta q t / V. The mass formulation's rise, pa + E ln(exp((p0 - pa)/E) +
  // q t / V) (Chamber.PressureRiseUnderConstantInflow), is lower by about 50 kPa at 1 s.
  const Result run = simulate_text(R"(
fluid: {air_fraction: 0, bulk_modulus: 1.5 GPa}
components:
  pump: {type: hydraulic.flow_source, flow: 1 L/min}
  chamber: {type: hydraulic.chamber, volume: 2 L, p0: 10 bar, formulation: volume}
connections:
  - [pump.a, chamber.a]
outputs: {p: chamber.p, mass: chamber.mass}
simulation: {t_end: 1 s, output_interval: 10 ms, rtol: 1e-9, atol: 1e-10}
)");
  const double pa = 101325.0, bulk = 1.5e9, q = 1e-3 / 60.0, volume = 2e-3;
  const auto p = run.column("p");
  const auto mass = run.column("mass");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double t = run.recorder.times[i];
    const double expected = 10e5 + bulk * q * t / volume;
    EXPECT_NEAR(p[i], expected, 1e-7 * (expected - 10e5) + 1.0) << t;
    // rho(p) V grows by rho(p) q, not rho0 q: more than flowed in at reference density.
    if (t > 0.1) {
      EXPECT_GT(mass[i] - mass[0], kRho * q * t) << t;
    }
  }
  const double by_mass = pa + bulk * std::log(std::exp((10e5 - pa) / bulk) + q * 1.0 / volume);
  EXPECT_GT(p.back() - by_mass, 4e4);  // the two formulations do differ
}

// For every storage element, at the same state, the mass formulation's flow is
// (rho(p)/rho0) times the volume formulation's; rho = rho0 exp((p - pa)/E) without air.
TEST(Chamber, EveryStorageElementsFormulationsDifferByTheDensityRatio) {
  Fluid oil;
  oil.air_fraction = 0.0;
  oil.bulk_modulus = 1e9;
  struct Case {
    std::string type;
    std::map<std::string, std::string> parameters;
    std::vector<std::string> storage_ports;  // rows that are storage flows
    std::string node_variable;               // or the internal node of a line
  };
  const std::vector<Case> cases = {
      {"hydraulic.chamber", {{"volume", "1 L"}, {"p0", "50 bar"}}, {"a"}, ""},
      {"hydraulic.cylinder",
       {{"piston_diameter", "60 mm"},
        {"rod_diameter", "30 mm"},
        {"stroke", "0.2 m"},
        {"p0", "70 bar"}},
       {"rebound", "compression"},
       ""},
      {"hydraulic.accumulator",
       {{"volume", "0.5 L"}, {"precharge", "53 bar"}, {"p0", "70 bar"}},
       {"a"},
       ""},
      {"hydraulic.line",
       {{"diameter", "13 mm"}, {"length", "2.5 m"}, {"p0", "30 bar"}},
       {},
       "p_mid"},
  };
  for (const Case& c : cases) {
    auto parameters = c.parameters;
    ComponentHarness by_mass(c.type, parameters, oil);
    parameters["formulation"] = "volume";
    ComponentHarness by_volume(c.type, parameters, oil);
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      by_mass.randomize(seed, 0.2);
      if (!c.node_variable.empty()) {
        // Both ends at the node's pressure: the line's residual is then its storage flow.
        const double p = by_mass.y[by_mass.variable_slot(c.node_variable)];
        by_mass.y[by_mass.port_slot("a")] = by_mass.y[by_mass.port_slot("b")] = p;
      }
      by_volume.y = by_mass.y;
      by_volume.yp = by_mass.yp;
      const std::vector<double> mass_rows = by_mass.residual();
      const std::vector<double> volume_rows = by_volume.residual();
      std::vector<std::pair<int, double>> rows;  // row, its pressure
      for (const std::string& port : c.storage_ports) {
        rows.emplace_back(by_mass.port_slot(port), by_mass.y[by_mass.port_slot(port)]);
      }
      if (!c.node_variable.empty()) {
        const int slot = by_mass.variable_slot(c.node_variable);
        rows.emplace_back(slot, by_mass.y[slot]);
      }
      for (const auto& [row, p] : rows) {
        const double ratio = std::exp((p - 101325.0) / 1e9);
        const double row_value = volume_rows[static_cast<std::size_t>(row)];
        EXPECT_NEAR(mass_rows[static_cast<std::size_t>(row)], ratio * row_value,
                    1e-12 * std::fabs(ratio * row_value))
            << c.type << " row " << row << " seed " << seed;
        EXPECT_GT(std::fabs(row_value), 0.0) << c.type << ": a vacuous comparison";
      }
    }
  }
}

TEST(Chamber, ClosedCircuitConservesFluidMassInTheMassFormulation) {
  // Two chambers with entrained air (pressure-dependent rho and E) equalizing through a
  // laminar restrictor: rho(p1) V1 + rho(p2) V2 stays what it was.
  const Result run = simulate_text(R"(
components:
  high: {type: hydraulic.chamber, volume: 0.5 L, p0: 100 bar}
  low: {type: hydraulic.chamber, volume: 2 L, p0: 2 bar}
  restrictor: {type: hydraulic.laminar_orifice, conductance: 2 L/min/bar}
connections:
  - [high.a, restrictor.a]
  - [restrictor.b, low.a]
outputs: {m_high: high.mass, m_low: low.mass}
simulation: {t_end: 2 s, output_interval: 5 ms, rtol: 1e-9, atol: 1e-10}
)");
  const auto high = run.column("m_high");
  const auto low = run.column("m_low");
  const double total = high[0] + low[0];
  for (std::size_t i = 0; i < high.size(); ++i) {
    EXPECT_NEAR(high[i] + low[i], total, 1e-10 * total) << run.recorder.times[i];
  }
  EXPECT_GT(high[0] - high.back(), 1e-3 * total);  // mass moved
}

// ---- volume ----

TEST(Volume, ClassicLawIsAlsoAnExactMassBalance) {
  // q = V/B dp/dt: p(t) = p0 + B q t / V, and mass = rho0 V (1 + (p - pa)/B) grows by
  // exactly rho0 q t.
  const Result run = simulate_text(R"(
fluid: {bulk_modulus: 1.5 GPa}
components:
  pump: {type: hydraulic.flow_source, flow: 1 L/min}
  volume: {type: hydraulic.volume, volume: 2 L, p0: 10 bar}
connections:
  - [pump.a, volume.a]
outputs: {p: volume.a, mass: volume.mass}
simulation: {t_end: 1 s, output_interval: 10 ms, rtol: 1e-9, atol: 1e-10}
)");
  const double q = 1e-3 / 60.0;
  const auto p = run.column("p");
  const auto mass = run.column("mass");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double t = run.recorder.times[i];
    EXPECT_NEAR(p[i], 10e5 + 1.5e9 * q * t / 2e-3, 1e-7 * 1.5e9 * q * t / 2e-3 + 1.0) << t;
    EXPECT_NEAR(mass[i] - mass[0], kRho * q * t, 1e-8 * kRho * q + 1e-12) << t;
  }
}

// ---- laminar orifice ----

TEST(LaminarOrifice, FlowIsTheConductanceTimesThePressureDropBothWays) {
  ComponentHarness restrictor("hydraulic.laminar_orifice", {{"conductance", "1 L/min/bar"}});
  const int a = restrictor.port_slot("a");
  restrictor.y[restrictor.port_slot("b")] = 50e5;
  const double conductance = 1e-3 / 60.0 / 1e5;
  for (double dp : {-20e5, -1.0, 0.0, 1e-3, 3e5, 40e5}) {
    restrictor.y[a] = 50e5 + dp;
    EXPECT_NEAR(restrictor.observable("flow"), conductance * dp, 1e-14 * conductance * 40e5) << dp;
    EXPECT_NEAR(restrictor.observable("dp"), dp, 1e-9) << dp;
  }
}

TEST(LaminarOrifice, TwoVolumesEqualizeExponentially) {
  // C1 p1' = -G (p1 - p2), C2 p2' = G (p1 - p2), C = V/B: the difference decays as
  // exp(-G (1/C1 + 1/C2) t) to the volume-weighted mean.
  const Result run = simulate_text(R"(
fluid: {bulk_modulus: 1.5 GPa}
components:
  high: {type: hydraulic.volume, volume: 0.5 L, p0: 100 bar}
  low: {type: hydraulic.volume, volume: 2 L, p0: 5 bar}
  restrictor: {type: hydraulic.laminar_orifice, conductance: 4 L/min/bar}
connections:
  - [high.a, restrictor.a]
  - [restrictor.b, low.a]
outputs: {p_high: high.a, p_low: low.a, flow: restrictor.flow, m_high: high.mass,
          m_low: low.mass}
simulation: {t_end: 3 s, output_interval: 5 ms, rtol: 1e-10, atol: 1e-10}
)");
  const double conductance = 4e-3 / 60.0 / 1e5, bulk = 1.5e9;
  const double rate = conductance * bulk * (1.0 / 0.5e-3 + 1.0 / 2e-3);  // 2.5 1/s
  const double mean = (0.5 * 100e5 + 2.0 * 5e5) / 2.5;
  const auto high = run.column("p_high");
  const auto low = run.column("p_low");
  const auto flow = run.column("flow");
  const auto m_high = run.column("m_high");
  const auto m_low = run.column("m_low");
  for (std::size_t i = 0; i < high.size(); ++i) {
    const double t = run.recorder.times[i];
    const double difference = 95e5 * std::exp(-rate * t);
    EXPECT_NEAR(high[i] - low[i], difference, 1e-6 * 95e5) << t;
    EXPECT_NEAR(0.5 * high[i] + 2.0 * low[i], 2.5 * mean, 1e-9 * 2.5 * mean) << t;
    EXPECT_NEAR(flow[i], conductance * (high[i] - low[i]), 1e-12) << t;
    EXPECT_NEAR(m_high[i] + m_low[i], m_high[0] + m_low[0], 1e-10 * (m_high[0] + m_low[0]));
  }
  EXPECT_LT(high.back() - low.back(), 1e-3 * 95e5);  // equalized: not a vacuous check
}

// ---- accumulator ----

Result fill_accumulator(const std::string& p0, const std::string& gamma) {
  return simulate_text(fmt::format(R"(
fluid: {{air_fraction: 0}}
components:
  pump: {{type: hydraulic.flow_source, flow: 6 L/min}}
  accumulator: {{type: hydraulic.accumulator, volume: 0.5 L, precharge: 53 bar, p0: {},
                gamma: {}}}
connections:
  - [pump.a, accumulator.a]
outputs: {{p: accumulator.a, p_gas: accumulator.gas_pressure, v_gas: accumulator.gas_volume,
          mass: accumulator.mass}}
simulation: {{t_end: 2 s, output_interval: 5 ms, rtol: 1e-9, atol: 1e-10}}
)",
                                   p0, gamma));
}

TEST(Accumulator, PolytropicGasLawAndMassBalance) {
  for (const char* gamma : {"1.4", "1.0"}) {
    const Result run = fill_accumulator("70 bar", gamma);
    const double n = std::stod(gamma);
    const auto p_gas = run.column("p_gas");
    const auto v_gas = run.column("v_gas");
    const auto mass = run.column("mass");
    const double invariant = 53e5 * std::pow(0.5e-3, n);
    for (std::size_t i = 0; i < p_gas.size(); ++i) {
      EXPECT_NEAR(p_gas[i] * std::pow(v_gas[i], n), invariant, 1e-9 * invariant);
      // Liquid mass grows by exactly rho0 q t.
      EXPECT_NEAR(mass[i] - mass[0], kRho * 1e-4 * run.recorder.times[i], 1e-6 * kRho * 1e-4);
    }
    EXPECT_LT(v_gas.back(), 0.6 * v_gas.front());  // the gas was compressed substantially
  }
}

TEST(Accumulator, EmptyUpToPrechargeThenCharges) {
  const Result run = fill_accumulator("30 bar", "1.4");
  const auto p = run.column("p");
  const auto p_gas = run.column("p_gas");
  const auto v_gas = run.column("v_gas");
  bool charged_seen = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] <= 53e5) {
      EXPECT_EQ(v_gas[i], 0.5e-3) << "empty: gas at its full volume";
      EXPECT_EQ(p_gas[i], 53e5) << "empty: gas at precharge";
    } else if (p[i] >= 53e5 * (1.0 + 1e-3)) {  // above the blend of 0.1 % of the precharge
      charged_seen = true;
      EXPECT_NEAR(p_gas[i], p[i], 1e-15 * p[i]);
    }
  }
  EXPECT_TRUE(charged_seen);
  // Below precharge only the 1 cm^3 of port liquid is compliant: 23 bar in milliseconds.
  EXPECT_GT(p[2], 53e5);
  // Through the blend too the oil stored grows by exactly rho0 q t: the rate of the liquid
  // volume is the derivative of the volume itself.
  const auto mass = run.column("mass");
  for (std::size_t i = 0; i < mass.size(); ++i) {
    EXPECT_NEAR(mass[i] - mass[0], kRho * 1e-4 * run.recorder.times[i], 1e-6 * kRho * 1e-4);
  }
}

TEST(Accumulator, HoldsExactlyNoOilUpToItsPrechargeAndStartsThere) {
  ComponentHarness accumulator(
      "hydraulic.accumulator",
      {{"volume", "0.5 L"}, {"precharge", "53 bar"}, {"dead_volume", "3e-6"}});
  const int a = accumulator.port_slot("a");
  EXPECT_EQ(accumulator.y[a], 53e5) << "p0 defaults to the precharge";
  for (double p : {53e5, std::nextafter(53e5, 0.0), 40e5, 1e5}) {
    accumulator.y[a] = p;
    EXPECT_EQ(accumulator.observable("gas_volume"), 0.5e-3) << p;
    EXPECT_EQ(accumulator.observable("liquid_volume"), 3e-6) << "only the dead volume, " << p;
    EXPECT_EQ(accumulator.observable("gas_pressure"), 53e5) << p;
  }
  // Just above the precharge the oil comes in; from 0.1 % above it the gas law is exact.
  accumulator.y[a] = 53e5 * (1.0 + 1e-6);
  EXPECT_GT(accumulator.observable("liquid_volume"), 3e-6);
  for (double p : {53e5 * (1.0 + 1e-3), 60e5, 200e5}) {
    accumulator.y[a] = p;
    EXPECT_NEAR(accumulator.observable("gas_pressure"), p, 1e-15 * p);
    EXPECT_NEAR(accumulator.observable("gas_volume"), 0.5e-3 * std::pow(53e5 / p, 1.0 / 1.4),
                1e-15 * 0.5e-3);
  }
  // The reference shows the default for what it is.
  const Declaration declaration =
      declaration_of(*Registry::instance().find("hydraulic.accumulator"));
  const int p0 = declaration.find_parameter("p0");
  ASSERT_GE(p0, 0);
  EXPECT_EQ(declaration.parameters[static_cast<std::size_t>(p0)].default_text, "precharge");
}

TEST(Accumulator, OwnOilModulusBehindALaminarInletFillsExponentially) {
  // Empty (below precharge), only the dead volume takes oil. With the accumulator's own
  // constant-modulus oil (bulk_modulus 1 GPa, no air, while the netlist's fluid has
  // 1.5 GPa and air) and the volume formulation its compliance is C = V_dead / B, so
  // behind R_l from a supply p_s: p = p_s - (p_s - p0) exp(-t / (R_l C)), R_l C = 0.1 s.
  const Result run = simulate_text(R"(
components:
  supply: {type: hydraulic.pressure_source, pressure: 20 bar}
  accumulator: {type: hydraulic.accumulator, volume: 0.5 L, precharge: 50 bar, dead_volume: 1 L,
                p0: 10 bar, bulk_modulus: 1 GPa, air_fraction: 0, formulation: volume,
                inlet_laminar_resistance: 1e11 Pa*s/m^3}
connections:
  - [supply.a, accumulator.a]
outputs: {p: accumulator.p_inside, flow: accumulator.flow, v_liquid: accumulator.liquid_volume}
simulation: {t_end: 0.5 s, output_interval: 5 ms, rtol: 1e-10, atol: 1e-10}
)");
  const auto p = run.column("p");
  const auto flow = run.column("flow");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double t = run.recorder.times[i];
    const double expected = 20e5 - 10e5 * std::exp(-t / 0.1);
    EXPECT_NEAR(p[i], expected, 1e-6 * 10e5) << t;
    EXPECT_NEAR(flow[i], (20e5 - p[i]) / 1e11, 1e-9 * 1e-5) << t;
    EXPECT_EQ(run.column("v_liquid")[i], 1e-3) << "empty throughout, " << t;
  }
  EXPECT_GT(p.back(), 19.9e5);
}

TEST(Accumulator, InletDropFollowsItsLawAtConstantFlowAndTheMassIsKept) {
  // A pump's constant 6 L/min (1e-4 m^3/s) through the inlet: p_a - p_inside is the law's
  // drop at that flow throughout, and the oil stored grows by rho0 q t.
  for (const char* laminar : {"1e9 Pa*s/m^3", "0"}) {
    const Result run = simulate_text(fmt::format(R"(
components:
  pump: {{type: hydraulic.flow_source, flow: 6 L/min}}
  accumulator: {{type: hydraulic.accumulator, volume: 0.5 L, precharge: 53 bar, p0: 70 bar,
                inlet_laminar_resistance: {}, inlet_turbulent_resistance: 1e13 Pa*s^2/m^6}}
connections:
  - [pump.a, accumulator.a]
outputs: {{p_a: accumulator.a, p_inside: accumulator.p_inside, mass: accumulator.mass}}
simulation: {{t_end: 1 s, output_interval: 10 ms, rtol: 1e-9, atol: 1e-10}}
)",
                                                 laminar));
    const double q = 1e-4, r_l = std::string(laminar) == "0" ? 0.0 : 1e9, r_t = 1e13;
    const auto p_a = run.column("p_a");
    const auto p_inside = run.column("p_inside");
    const auto mass = run.column("mass");
    for (std::size_t i = 0; i < p_a.size(); ++i) {
      const double t = run.recorder.times[i];
      const double drop = p_a[i] - p_inside[i];
      // Turbulent only, the law is linear below dp_t = 1 kPa: dp = R_t q sqrt(q^2 + dp_t/R_t).
      const double expected =
          r_l > 0.0 ? r_l * q + r_t * q * q : r_t * q * std::sqrt(q * q + 1e3 / r_t);
      EXPECT_NEAR(drop, expected, 1e-6 * expected) << t;
      EXPECT_NEAR(mass[i] - mass[0], kRho * q * t, 1e-6 * kRho * q) << t;
    }
    EXPECT_GT(p_inside.back(), 1.2 * p_inside.front());  // it did fill
  }
}

// ---- cylinder ----

TEST(Cylinder, StaticForceBalance) {
  const Result run = simulate_text(R"(
components:
  rod_mount: {type: translational.ground}
  body_mount: {type: translational.ground}
  cylinder: {type: hydraulic.cylinder, piston_diameter: 60 mm, rod_diameter: 30 mm,
             stroke: 0.2 m}
  rebound_supply: {type: hydraulic.pressure_source, pressure: 80 bar}
  compression_supply: {type: hydraulic.pressure_source, pressure: 50 bar}
connections:
  - [rod_mount.p, cylinder.rod]
  - [body_mount.p, cylinder.body]
  - [rebound_supply.a, cylinder.rebound]
  - [compression_supply.a, cylinder.compression]
outputs: {force: cylinder.force, rod_reaction: rod_mount.force, body_reaction: body_mount.force}
simulation: {t_end: 0.01 s}
)");
  const double piston = std::numbers::pi / 4.0 * 0.06 * 0.06;
  const double annulus = piston - std::numbers::pi / 4.0 * 0.03 * 0.03;
  const double expected = 80e5 * annulus - 50e5 * piston + 101325.0 * (piston - annulus);
  EXPECT_NEAR(run.column("force").back(), expected, 1e-9 * std::fabs(expected));
  // The cylinder pulls the rod mount towards the body (-T) and the body mount towards
  // the rod (+T); the mounts report the force the net exerts on them.
  EXPECT_NEAR(run.column("rod_reaction").back(), -expected, 1e-6 * std::fabs(expected));
  EXPECT_NEAR(run.column("body_reaction").back(), expected, 1e-6 * std::fabs(expected));
}

TEST(Cylinder, ClosedDamperCircuitConservesFluidMassOverACycle) {
  const Result run = simulate_text(R"(
components:
  actuator: {type: translational.prescribed_motion, kind: sine, amplitude: 25 mm, frequency: 2 Hz}
  frame: {type: translational.ground}
  damper: {type: hydraulic.cylinder, piston_diameter: 60 mm, rod_diameter: 30 mm, stroke: 0.2 m,
           p0: 70 bar}
  piston_orifice: {type: hydraulic.orifice, diameter: 3.5 mm}
  accumulator: {type: hydraulic.accumulator, volume: 0.5 L, precharge: 53 bar, p0: 70 bar}
connections:
  - [actuator.p, damper.rod]
  - [frame.p, damper.body]
  - [damper.rebound, piston_orifice.a]
  - [damper.compression, piston_orifice.b, accumulator.a]
outputs: {cylinder_mass: damper.mass, accumulator_mass: accumulator.mass, force: damper.force}
simulation: {t_end: 1 s, output_interval: 1 ms, rtol: 1e-8, atol: 1e-9}
)");
  const auto cylinder = run.column("cylinder_mass");
  const auto accumulator = run.column("accumulator_mass");
  const double total = cylinder[0] + accumulator[0];
  double worst = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < cylinder.size(); ++i) {
    worst = std::max(worst, std::fabs(cylinder[i] + accumulator[i] - total) / total);
    moved = std::max(moved, std::fabs(accumulator[i] - accumulator[0]));
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(moved, 1e-3 * total);  // the rod volume did move in and out of the accumulator
}

// ---- servo valve ----

TEST(ServoValve, SpoolStepFollowsTheSecondOrderLag) {
  const Result run = simulate_text(R"(
components:
  command: {type: signal.step, height: 0.5, time: 0.01 s}
  valve: {type: hydraulic.servo_valve, max_area: 10 mm^2, natural_frequency: 100 rad/s,
          damping_ratio: 0.5}
  tank: {type: hydraulic.tank}
connections:
  - [command.y, valve.u]
  - [tank.a, valve.P, valve.T, valve.A, valve.B]
outputs: {x: valve.x}
simulation: {t_end: 0.15 s, output_interval: 0.5 ms, rtol: 1e-9, atol: 1e-10}
)");
  const double wn = 100.0, zeta = 0.5, wd = wn * std::sqrt(1.0 - zeta * zeta);
  const auto x = run.column("x");
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = run.recorder.times[i] - 0.01;
    const double expected =
        t < 0 ? 0.0
              : 0.5 * (1.0 - std::exp(-zeta * wn * t) *
                                 (std::cos(wd * t) +
                                  zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t)));
    EXPECT_NEAR(x[i], expected, 1e-6) << t;
  }
}

TEST(ServoValve, FullOpeningFlowMatchesTheOrificeLaw) {
  const Result run = simulate_text(R"(
fluid: {air_fraction: 0, bulk_modulus: 1e15 Pa}
components:
  command: {type: signal.constant, value: 1.05}
  valve: {type: hydraulic.servo_valve, max_area: 10 mm^2, cq: 0.67, leakage_fraction: 0,
          transition_pressure: 1 Pa}
  supply: {type: hydraulic.pressure_source, pressure: 100 bar}
  load_a: {type: hydraulic.pressure_source, pressure: 60 bar}
  load_b: {type: hydraulic.pressure_source, pressure: 30 bar}
  tank: {type: hydraulic.tank}
connections:
  - [command.y, valve.u]
  - [supply.a, valve.P]
  - [load_a.a, valve.A]
  - [load_b.a, valve.B]
  - [tank.a, valve.T]
outputs: {flow_A: valve.flow_A, flow_B: valve.flow_B, opening: valve.opening}
simulation: {t_end: 0.2 s, output_interval: 10 ms}
)");
  EXPECT_DOUBLE_EQ(run.column("opening").back(), 1.0);
  const double p_to_a = 0.67 * 10e-6 * std::sqrt(2.0 * 40e5 / kRho);
  const double b_to_t = 0.67 * 10e-6 * std::sqrt(2.0 * (30e5 - 101325.0) / kRho);
  EXPECT_NEAR(run.column("flow_A").back(), p_to_a, 1e-6 * p_to_a);
  EXPECT_NEAR(run.column("flow_B").back(), -b_to_t, 1e-6 * b_to_t);
}

}  // namespace
}  // namespace hpsim
