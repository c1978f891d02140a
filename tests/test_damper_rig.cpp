// The damper variants on the rig: they run, their loops close, the proposed damper's
// F-V loop is narrower than the dual-accumulator damper's, fluid is conserved; the locked
// oil column's stiffness and the small-signal hysteresis against their closed forms.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "framework/analysis/damper_loop.hpp"
#include "framework/assembly/system.hpp"
#include "framework/core/fluid.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

struct RigRun : testing::SimulationRun {
  DamperLoopMetrics loop() const {
    return analyze_damper_loop(recorder.times, column("displacement"), column("velocity"),
                               column("force"), 1.0 / 3.0, 0.34);
  }
};

RigRun run_rig(const std::string& variant, const LoadOptions& options = {}) {
  return {testing::simulate_file("models/damper_rig/" + variant + ".yaml", options)};
}

TEST(DamperRig, EveryVariantRunsAndItsLoopEnergyIsConsistent) {
  for (const char* variant : {"hydraulic_single_rod", "hydraulic", "compression_accumulator",
                              "rebound_accumulator", "hydro_pneumatic", "proposed_hpd"}) {
    const RigRun run = run_rig(variant);
    const DamperLoopMetrics loop = run.loop();
    ASSERT_TRUE(loop.force_mode3 && loop.force_mode4 && loop.force_mode1 && loop.force_mode2)
        << variant;
    // A damper dissipates: positive energy per cycle, and the F-D loop area is the same
    // integral taken over displacement.
    EXPECT_GT(loop.energy_per_cycle, 100.0) << variant;
    EXPECT_NEAR(loop.fd_loop_area, loop.energy_per_cycle, 1e-3 * loop.energy_per_cycle) << variant;
    EXPECT_NEAR(loop.max_velocity, 2.0 * M_PI * 3.0 * 0.025, 1e-3) << variant;
  }
}

TEST(DamperRig, ProposedLoopIsNarrowerThanTheDualAccumulatorsAtModerateVelocity) {
  const DamperLoopMetrics proposed = run_rig("proposed_hpd").loop();
  const DamperLoopMetrics dual = run_rig("hydro_pneumatic").loop();
  EXPECT_LT(*proposed.rebound_hysteresis, 0.5 * *dual.rebound_hysteresis);
  EXPECT_LT(*proposed.compression_hysteresis, *dual.compression_hysteresis);
}

TEST(DamperRig, ProposedDamperConservesFluidInItsClosedCircuit) {
  const RigRun run = run_rig("proposed_hpd");
  // The net flow into the upper accumulator through check valves 1 and 2, integrated,
  // equals the liquid it gained, read from its gas pressure by the polytropic law (the
  // 1 cm^3 of port liquid is compressible too: hence the 2 % tolerance).
  const auto q_in_upper = run.column("q_cv1");
  const auto q_out_upper = run.column("q_cv2");
  const auto p_gas = run.column("p_gas_rebound");
  double net_volume = 0.0;
  for (std::size_t i = 1; i < q_in_upper.size(); ++i) {
    const double dt = run.recorder.times[i] - run.recorder.times[i - 1];
    net_volume +=
        0.5 * dt * ((q_in_upper[i] - q_out_upper[i]) + (q_in_upper[i - 1] - q_out_upper[i - 1]));
  }
  // Gas volume from the polytropic law at the recorded gas pressure.
  const double v0 = 0.2e-3, p_pre = 5.3e6, gamma = 1.4;
  auto gas_volume = [&](double p) {
    return p > p_pre ? v0 * std::pow(p_pre / p, 1.0 / gamma) : v0;
  };
  const double liquid_change = gas_volume(p_gas.front()) - gas_volume(p_gas.back());
  EXPECT_GT(std::fabs(net_volume), 1e-7);  // the valves did pass fluid
  EXPECT_NEAR(net_volume, liquid_change, 0.02 * std::fabs(liquid_change) + 2e-9);
}

// The damper geometry of models/dampers/parameters.yaml at mid-stroke.
constexpr double kPistonArea = std::numbers::pi / 4.0 * 0.06 * 0.06;
constexpr double kAnnulusArea = std::numbers::pi / 4.0 * (0.06 * 0.06 - 0.03 * 0.03);
constexpr double kRodArea = kPistonArea - kAnnulusArea;
constexpr double kVolumeRebound = 50e-6 + kAnnulusArea * 0.1;
constexpr double kVolumeCompression = 50e-6 + kPistonArea * 0.1;
constexpr double kChamberPressure = 7e6, kCrackingPressure = 0.5e6;

// The effective bulk modulus E(p) and density ratio rho(p)/rho0 of the default fluid
// (framework/core/fluid.hpp; the air is isothermal, n = 1).
struct Oil {
  double bulk_modulus, density_ratio;
};
Oil oil_at(double p) {
  const Fluid fluid;
  const double atmosphere = 101325.0;
  const double liquid = std::exp(-(p - atmosphere) / fluid.bulk_modulus);
  const double volume = liquid + fluid.air_fraction * atmosphere / p;
  const double compliance = liquid / fluid.bulk_modulus + fluid.air_fraction * atmosphere / (p * p);
  return {volume / compliance, (1.0 + fluid.air_fraction) / volume};
}

// First harmonic of force over displacement, K = F1 / z1, over the last `periods` of a
// stroke at `frequency`.
std::complex<double> dynamic_stiffness(const RigRun& run, double frequency, int periods) {
  const auto& t = run.recorder.times;
  const auto z = run.column("displacement");
  const auto f = run.column("force");
  const double start = t.back() - periods / frequency - 1e-9;
  std::complex<double> force(0.0), stroke(0.0);
  double mean = 0.0;
  int count = 0;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if (t[i] < start) continue;
    mean += f[i];
    ++count;
  }
  mean /= count;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if (t[i] < start) continue;
    const std::complex<double> phase = std::polar(1.0, -2.0 * std::numbers::pi * frequency * t[i]);
    force += (f[i] - mean) * phase;
    stroke += z[i] * phase;
  }
  return force / stroke;
}

TEST(DamperRig, LockedOilColumnHasTheStiffnessBulkModulusTimesRodAreaSquaredOverVolume) {
  // The paper's single-rod hydraulic damper, and the proposed one while its check valves
  // stay shut, carry the rod on the oil of both chambers (the orifice keeps them at one
  // pressure at 1 Hz): k = E A_rod^2 / (V_r + V_c), 1.24 MN/m. The pressure swing
  // k z / A_rod reaches the 0.5 MPa cracking pressure at z = 0.285 mm.
  const double stiffness = oil_at(kChamberPressure).bulk_modulus * kRodArea * kRodArea /
                           (kVolumeRebound + kVolumeCompression);
  const double cracking_stroke = kCrackingPressure * kRodArea / stiffness;
  EXPECT_NEAR(cracking_stroke, 0.285e-3, 0.002e-3);
  auto stroke = [](double amplitude) {
    LoadOptions options;
    options.overrides = {{"amplitude", fmt::format("{:.9g} m", amplitude)}, {"frequency", "1 Hz"}};
    return options;
  };
  auto valves_open = [](const RigRun& run) {
    double largest = 0.0;
    for (const char* valve : {"q_cv1", "q_cv2", "q_cv3", "q_cv4"}) {
      for (double q : run.column(valve)) largest = std::max(largest, std::fabs(q));
    }
    return largest > 0.0;
  };
  for (const char* variant : {"hydraulic_single_rod", "proposed_hpd"}) {
    const RigRun run = run_rig(variant, stroke(0.7 * cracking_stroke));
    const std::complex<double> k = dynamic_stiffness(run, 1.0, 1);
    EXPECT_NEAR(k.real(), stiffness, 2e-3 * stiffness) << variant;
    EXPECT_LT(std::fabs(k.imag()), 0.02 * stiffness) << variant;
  }
  EXPECT_FALSE(valves_open(run_rig("proposed_hpd", stroke(0.7 * cracking_stroke))));
  EXPECT_TRUE(valves_open(run_rig("proposed_hpd", stroke(1.3 * cracking_stroke))));
}

// The proposed damper made linear: piston orifice and check valves with a constant
// conductance (pairs of check valves cracking at 0 Pa), strokes small enough for the gas
// to be linear. Its stiffness is the network of models/damper_rig/closed_form.py: nodes
// rebound, compression, upper and lower gas, capacitances V/E and V_gas/(gamma p0).
std::complex<double> network_stiffness(double omega, double orifice, double valve) {
  const Oil oil = oil_at(kChamberPressure);
  const double gas_volume = 0.2e-3 * std::pow(5.3 / 7.0, 1.0 / 1.4);
  const double gas =
      gas_volume / (1.4 * kChamberPressure) + (1e-6 + 0.2e-3 - gas_volume) / oil.bulk_modulus;
  // Storage flows are mass flows over rho0 and the valves' are not: conductances over
  // rho(p0)/rho0 against the capacitances.
  const double g_orifice = orifice / oil.density_ratio, g_valve = valve / oil.density_ratio;
  const std::complex<double> s(0.0, omega);
  Eigen::Matrix4cd y = Eigen::Matrix4cd::Zero();
  auto link = [&](int i, int j, double g) {
    y(i, i) += g;
    y(j, j) += g;
    y(i, j) -= g;
    y(j, i) -= g;
  };
  link(0, 1, g_orifice);
  link(0, 2, g_valve);
  link(1, 3, g_valve);
  y(0, 0) += s * kVolumeRebound / oil.bulk_modulus;
  y(1, 1) += s * kVolumeCompression / oil.bulk_modulus;
  y(2, 2) += s * gas;
  y(3, 3) += s * gas;
  const Eigen::Vector4cd flows(s * kAnnulusArea, -s * kPistonArea, 0.0, 0.0);
  const Eigen::Vector4cd p = y.fullPivLu().solve(flows);
  return kAnnulusArea * p(0) - kPistonArea * p(1);
}

TEST(DamperRig, SmallSignalHysteresisIsTwiceTheStorageStiffnessTimesTheStroke) {
  // A linear damper F = k' z + c' v at z = A sin(w t): at the velocity v* the two F-V
  // branches sit at z = +-A sqrt(1 - (v*/(w A))^2), so the hysteresis is 2 k' times that.
  // k' grows with the check-valve gradient g as the gas follows the chamber pressure
  // (valve time constant V_gas/(gamma p0 g) against 1/w): this is why the rig's
  // hysteresis grows from 0.3 to 10 L/min/bar.
  const double amplitude = 0.2e-3, frequency = 3.0, orifice = 1e-10;
  const double omega = 2.0 * std::numbers::pi * frequency;
  const double at = 0.7 * omega * amplitude;
  double previous = 0.0;
  for (double gradient : {0.3, 1.0, 10.0}) {
    const std::string text = fmt::format(R"(
model: linear_proposed_rig
parameters: {{gradient: {} L/min/bar, orifice: {} m^3/s/Pa}}
components:
  actuator: {{type: translational.prescribed_motion, kind: sine, amplitude: {} m,
             frequency: {} Hz}}
  frame: {{type: translational.ground}}
  damper: {{type: hydraulic.cylinder, piston_diameter: 60 mm, rod_diameter: 30 mm,
           stroke: 200 mm, dead_volume_rebound: 50 cm^3, dead_volume_compression: 50 cm^3,
           p0: 7 MPa}}
  forward: {{type: hydraulic.check_valve, cracking_pressure: 0 Pa, gradient: $orifice,
            transition_pressure: 1 Pa}}
  backward: {{type: hydraulic.check_valve, cracking_pressure: 0 Pa, gradient: $orifice,
             transition_pressure: 1 Pa}}
  cv1: {{type: hydraulic.check_valve, cracking_pressure: 0 Pa, gradient: $gradient,
        transition_pressure: 1 Pa}}
  cv2: {{type: hydraulic.check_valve, cracking_pressure: 0 Pa, gradient: $gradient,
        transition_pressure: 1 Pa}}
  cv3: {{type: hydraulic.check_valve, cracking_pressure: 0 Pa, gradient: $gradient,
        transition_pressure: 1 Pa}}
  cv4: {{type: hydraulic.check_valve, cracking_pressure: 0 Pa, gradient: $gradient,
        transition_pressure: 1 Pa}}
  upper: {{type: hydraulic.accumulator, volume: 0.2 L, precharge: 5.3 MPa, p0: 7 MPa}}
  lower: {{type: hydraulic.accumulator, volume: 0.2 L, precharge: 5.3 MPa, p0: 7 MPa}}
connections:
  - [actuator.p, damper.rod]
  - [frame.p, damper.body]
  - [damper.rebound, forward.a, backward.b, cv1.a, cv2.b]
  - [damper.compression, forward.b, backward.a, cv3.a, cv4.b]
  - [upper.a, cv1.b, cv2.a]
  - [lower.a, cv3.b, cv4.a]
outputs: {{displacement: damper.z, velocity: damper.velocity, force: damper.force}}
simulation: {{t_end: 4 s, output_interval: 0.25 ms, rtol: 1e-8}}
)",
                                         gradient, orifice, amplitude, frequency);
    const RigRun run{testing::simulate_text(text)};
    const std::complex<double> measured = dynamic_stiffness(run, frequency, 3);
    const std::complex<double> expected =
        network_stiffness(omega, orifice, gradient * 1e-3 / 60.0 / 1e5);
    EXPECT_NEAR(measured.real(), expected.real(), 5e-3 * std::abs(expected)) << gradient;
    EXPECT_NEAR(measured.imag(), expected.imag(), 5e-3 * std::abs(expected)) << gradient;
    const DamperLoopMetrics loop =
        analyze_damper_loop(run.recorder.times, run.column("displacement"), run.column("velocity"),
                            run.column("force"), 1.0 / frequency, at);
    const double width = 2.0 * expected.real() * amplitude * std::sqrt(1.0 - 0.49);
    ASSERT_TRUE(loop.rebound_hysteresis && loop.compression_hysteresis) << gradient;
    EXPECT_NEAR(*loop.rebound_hysteresis, width, 0.01 * width) << gradient;
    EXPECT_NEAR(*loop.compression_hysteresis, width, 0.01 * width) << gradient;
    EXPECT_GT(width, 2.0 * previous) << gradient;
    previous = width;
  }
}

// A sampled loop: z = A sin(w t), v = dz/dt, F = k z + c v (an ellipse in F-V).
struct SampledLoop {
  std::vector<double> time, displacement, velocity, force;
};

SampledLoop sampled_loop(std::size_t samples, double dt) {
  const double amplitude = 0.025, omega = 2.0 * std::numbers::pi * 3.0;
  SampledLoop loop;
  for (std::size_t i = 0; i < samples; ++i) {
    const double t = 0.1 + static_cast<double>(i) * dt;
    loop.time.push_back(t);
    loop.displacement.push_back(amplitude * std::sin(omega * t));
    loop.velocity.push_back(amplitude * omega * std::cos(omega * t));
    loop.force.push_back(2e4 * loop.displacement.back() + 3e3 * loop.velocity.back());
  }
  return loop;
}

DamperLoopWindow window_of(const SampledLoop& loop, double period) {
  DamperLoopWindow window(period);
  for (std::size_t i = 0; i < loop.time.size(); ++i) {
    window.add(loop.time[i], loop.displacement[i], loop.velocity[i], loop.force[i]);
  }
  return window;
}

// The window keeps the last period and the sample before it, which the samples 0.7 ms
// apart do not divide: the analysis is the whole run's to the last bit.
TEST(DamperLoopWindow, GivesWhatAnalyzingTheWholeRunGives) {
  const SampledLoop loop = sampled_loop(2000, 0.7e-3);
  for (double period : {1.0 / 3.0, 0.1, 0.7e-3, 1.4e-3}) {
    const DamperLoopMetrics whole =
        analyze_damper_loop(loop.time, loop.displacement, loop.velocity, loop.force, period, 0.3);
    const DamperLoopMetrics kept = window_of(loop, period).analyze(0.3);
    EXPECT_EQ(kept.cycle_start, whole.cycle_start) << period;
    EXPECT_EQ(kept.energy_per_cycle, whole.energy_per_cycle) << period;
    EXPECT_EQ(kept.fd_loop_area, whole.fd_loop_area) << period;
    EXPECT_EQ(kept.force_mode1, whole.force_mode1) << period;
    EXPECT_EQ(kept.force_mode2, whole.force_mode2) << period;
    EXPECT_EQ(kept.force_mode3, whole.force_mode3) << period;
    EXPECT_EQ(kept.force_mode4, whole.force_mode4) << period;
    EXPECT_EQ(kept.max_force, whole.max_force) << period;
    EXPECT_EQ(kept.min_force, whole.min_force) << period;
    EXPECT_EQ(kept.max_velocity, whole.max_velocity) << period;
  }
}

// A run shorter than the period, or of fewer than three samples, is refused as the
// whole-run analysis refuses it.
TEST(DamperLoopWindow, RefusesWhatTheWholeRunAnalysisRefuses) {
  for (const auto& [samples, period] : {std::pair{100, 0.1}, std::pair{2, 1e-4}}) {
    const SampledLoop loop = sampled_loop(static_cast<std::size_t>(samples), 1e-3);
    std::string whole, kept;
    try {
      analyze_damper_loop(loop.time, loop.displacement, loop.velocity, loop.force, period, 0.3);
    } catch (const std::invalid_argument& error) {
      whole = error.what();
    }
    try {
      window_of(loop, period).analyze(0.3);
    } catch (const std::invalid_argument& error) {
      kept = error.what();
    }
    EXPECT_FALSE(whole.empty()) << samples;
    EXPECT_EQ(kept, whole) << samples;
  }
}

}  // namespace
}  // namespace hpsim
