// The quarter car: closed-form frequency response, static equilibrium, the paper's
// Table 1 trend.
#include <gtest/gtest.h>

#include <complex>
#include <numbers>

#include "framework/metrics.hpp"
#include "framework/netlist.hpp"
#include "framework/recorder.hpp"
#include "framework/system.hpp"
#include "solvers/simulator.hpp"
#include "solvers/static_equilibrium.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

const std::string kModels = std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/";
constexpr double kMs = 2100, kMus = 600, kCus = 6000, kKs = 102600, kKus = 180000, kCs = 8000;

// |A_s / Z_r| of the linear quarter car; the tyre damping acts on the hub velocity.
double sprung_acceleration_gain(double frequency) {
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * frequency);
  const std::complex<double> suspension = kCs * s + kKs;
  const std::complex<double> body = kMs * s * s + suspension;
  const std::complex<double> wheel = kMus * s * s + (kCs + kCus) * s + kKs + kKus;
  const std::complex<double> zs_over_zr = kKus / (wheel * body / suspension - suspension);
  return std::abs(s * s * zs_over_zr);
}

TEST(QuarterCar, LinearModelMatchesTheClosedFormFrequencyResponse) {
  for (double frequency : {0.8, 1.2, 3.0, 9.0}) {
    LoadOptions options;
    options.overrides = {{"road.kind", "sine"},
                         {"road.amplitude", "10 mm"},
                         {"road.frequency", std::to_string(frequency)}};
    options.t_end = 24.0;
    const testing::SimulationRun run =
        testing::simulate_file("models/quarter_car/linear.yaml", options);
    const MemoryRecorder& recorder = run.recorder;
    // Amplitude by projection on sin and cos over the last whole periods (t >= 12 s:
    // the transient has decayed by e^-20).
    const int acc = run.output("sprung_acc");
    const double omega = 2.0 * std::numbers::pi * frequency;
    const double periods = std::floor((24.0 - 12.0) * frequency);
    const double start = 24.0 - periods / frequency;
    double sine = 0.0, cosine = 0.0;
    int count = 0;
    for (std::size_t i = 0; i + 1 < recorder.times.size(); ++i) {
      if (recorder.times[i] < start - 1e-9) continue;
      sine += recorder.rows[i][acc] * std::sin(omega * recorder.times[i]);
      cosine += recorder.rows[i][acc] * std::cos(omega * recorder.times[i]);
      ++count;
    }
    const double amplitude = 2.0 / count * std::hypot(sine, cosine);
    const double expected = 0.01 * sprung_acceleration_gain(frequency);
    EXPECT_NEAR(amplitude, expected, 0.005 * expected) << frequency << " Hz";
  }
}

TEST(QuarterCar, StartsAtStaticEquilibriumWithDeflectionMgOverK) {
  const Model model = load_model(kModels + "linear.yaml");
  System system(model);
  std::vector<double> y = system.start_y();
  const EquilibriumReport report = solve_static_equilibrium(system, 0.0, y);
  EXPECT_EQ(report.unknowns, 3);
  for (int i = 0; i < system.size(); ++i) {
    if (system.variable_name(i) == "spring.s") {
      EXPECT_NEAR(y[i], -kMs * 9.80665 / kKs, 1e-10);
    }
    if (system.variable_name(i) == "tyre.d0") {
      EXPECT_NEAR(y[i], (kMs + kMus) * 9.80665 / kKus, 1e-10);
    }
  }
  // Nothing moves before the first road step at 0.1 s: no drop transient.
  LoadOptions options;
  options.t_end = 0.09;
  const testing::SimulationRun settled =
      testing::simulate_file("models/quarter_car/proposed_hpd.yaml", options);
  const int acc = settled.output("sprung_acc");
  const int disp = settled.output("sprung_disp");
  for (const auto& row : settled.recorder.rows) {
    EXPECT_NEAR(row[acc], 0.0, 1e-6);
    EXPECT_NEAR(row[disp], 0.0, 1e-9);
  }
}

std::map<std::string, double> rms_of(const std::string& variant) {
  const Model model = load_model(kModels + variant + ".yaml");
  System system(model);
  MetricsRecorder metrics(model.outputs.size(), 0.0, nullptr);
  simulate(system, model.settings, metrics);
  std::map<std::string, double> rms;
  for (std::size_t i = 0; i < model.outputs.size(); ++i) {
    rms[model.outputs[i].name] = metrics.statistics()[i].rms();
  }
  return rms;
}

TEST(QuarterCar, ProposedAndHydraulicDampersRideBetterThanTheHydroPneumatic) {
  // Table 1's trend: lower RMS sprung acceleration with the proposed and the hydraulic
  // dampers than with the hydro-pneumatic one, with similar displacement and tyre load.
  const auto hydraulic = rms_of("hydraulic");
  const auto hydro_pneumatic = rms_of("hydro_pneumatic");
  const auto proposed = rms_of("proposed_hpd");
  EXPECT_LT(proposed.at("sprung_acc"), 0.85 * hydro_pneumatic.at("sprung_acc"));
  EXPECT_LT(hydraulic.at("sprung_acc"), 0.85 * hydro_pneumatic.at("sprung_acc"));
  for (const char* similar : {"sprung_disp", "tyre_load"}) {
    EXPECT_NEAR(proposed.at(similar), hydraulic.at(similar), 0.1 * hydraulic.at(similar))
        << similar;
    EXPECT_NEAR(hydro_pneumatic.at(similar), hydraulic.at(similar), 0.15 * hydraulic.at(similar))
        << similar;
  }
}

TEST(QuarterCar, SameSeedSameRoadDifferentSeedDifferentRoad) {
  LoadOptions short_run;
  short_run.t_end = 2.0;
  auto road = [&](const std::string& seed) {
    LoadOptions options = short_run;
    options.overrides = {{"seed", seed}};
    return testing::simulate_file("models/quarter_car/linear.yaml", options).column("road");
  };
  const auto first = road("1");
  EXPECT_EQ(first, road("1"));
  EXPECT_NE(first, road("2"));
  for (double level : first) EXPECT_LE(std::fabs(level), 0.1 + 1e-12);
}

}  // namespace
}  // namespace hpsim
