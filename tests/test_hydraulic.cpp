// The hydraulic library against closed forms and invariants.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/netlist.hpp"
#include "framework/recorder.hpp"
#include "framework/system.hpp"
#include "framework/testing.hpp"
#include "solvers/simulator.hpp"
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

// ---- check valve ----

TEST(CheckValve, NoFlowBelowCrackingAndGradientAbove) {
  ComponentHarness valve("hydraulic.check_valve",
                         {{"cracking_pressure", "0.5 MPa"}, {"gradient", "1 L/min/bar"}});
  const int a = valve.port_slot("a");
  const int b = valve.port_slot("b");
  valve.y[b] = 7e6;
  auto flow_at = [&](double dp) {
    valve.y[a] = 7e6 + dp;
    return valve.observable("flow");
  };
  for (double dp : {-2e6, 0.0, 4.9e5, 4.9999e5, 5e5}) EXPECT_EQ(flow_at(dp), 0.0) << dp;
  const double gradient = 1e-3 / 60.0 / 1e5;  // 1 L/min/bar in m^3/(s Pa)
  EXPECT_NEAR((flow_at(1.5e6) - flow_at(0.8e6)) / 0.7e6, gradient, 1e-12 * gradient);
  // Rounded corner: of width 1 kPa, flow meets the line q = grad (dp - p_crack - 500 Pa).
  EXPECT_NEAR(flow_at(1e6), gradient * (1e6 - 5e5 - 500.0), 1e-9 * gradient * 1e6);
}

TEST(CheckValve, OrificeLawOpensLinearlyBetweenCrackingAndSaturation) {
  Fluid oil;
  oil.air_fraction = 0.0;
  oil.bulk_modulus = 1e15;
  ComponentHarness valve("hydraulic.check_valve",
                         {{"law", "orifice"},
                          {"cracking_pressure", "0.5 MPa"},
                          {"saturation_pressure", "1.5 MPa"},
                          {"diameter", "4 mm"},
                          {"transition_pressure", "1 Pa"}},
                         oil);
  const int a = valve.port_slot("a");
  valve.y[valve.port_slot("b")] = 1e6;
  const double full_area = std::numbers::pi / 4.0 * 16e-6;
  for (double dp : {0.75e6, 1.0e6, 1.25e6, 3e6}) {
    valve.y[a] = 1e6 + dp;
    const double opening = std::min(1.0, (dp - 0.5e6) / 1e6);
    EXPECT_NEAR(valve.observable("opening"), opening, 1e-5) << dp;
    const double expected = 0.7 * opening * full_area * std::sqrt(2.0 * dp / kRho);
    EXPECT_NEAR(valve.observable("flow"), expected, 1e-5 * expected) << dp;
  }
  valve.y[a] = 1e6 + 0.4e6;
  EXPECT_EQ(valve.observable("flow"), 0.0);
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

// ---- accumulator ----

constexpr const char* kAccumulatorFill = R"(
fluid: {air_fraction: 0}
components:
  pump: {type: hydraulic.flow_source, flow: 6 L/min}
  accumulator: {type: hydraulic.accumulator, volume: 0.5 L, precharge: 53 bar, p0: P0,
                gamma: GAMMA}
connections:
  - [pump.a, accumulator.a]
outputs: {p: accumulator.a, p_gas: accumulator.gas_pressure, v_gas: accumulator.gas_volume,
          mass: accumulator.mass}
simulation: {t_end: 2 s, output_interval: 5 ms, rtol: 1e-9, atol: 1e-10}
)";

Result fill_accumulator(const std::string& p0, const std::string& gamma) {
  std::string text = kAccumulatorFill;
  text.replace(text.find("P0"), 2, p0);
  text.replace(text.find("GAMMA"), 5, gamma);
  return simulate_text(text);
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

TEST(Accumulator, EmptyBelowPrechargeThenCharges) {
  const Result run = fill_accumulator("30 bar", "1.4");
  const auto p = run.column("p");
  const auto p_gas = run.column("p_gas");
  const auto v_gas = run.column("v_gas");
  bool charged_seen = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] < 53e5 - 2.65e3) {  // below the 0.1 % blend around the precharge
      EXPECT_DOUBLE_EQ(v_gas[i], 0.5e-3) << "empty: gas at its full volume";
      EXPECT_DOUBLE_EQ(p_gas[i], 53e5) << "empty: gas at precharge";
    } else if (p[i] > 53e5 + 2.65e3) {
      charged_seen = true;
      EXPECT_NEAR(p_gas[i], p[i], 1e-9 * p[i]);
    }
  }
  EXPECT_TRUE(charged_seen);
  // Below precharge only the 1 cm^3 of port liquid is compliant: 23 bar in milliseconds.
  EXPECT_GT(p[2], 53e5);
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
