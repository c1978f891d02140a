// The quarter car: closed-form frequency response, static equilibrium, the paper's
// Table 1 trend, the proposed damper's locking at small road amplitudes.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <complex>
#include <numbers>

#include "framework/analysis/metrics.hpp"
#include "framework/assembly/system.hpp"
#include "framework/core/fluid.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "solvers/static_equilibrium.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

const std::string kModels = std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/";
constexpr double kMs = 2100, kMus = 600, kCus = 6000, kKs = 102600, kKus = 180000, kCs = 8000;

// The linear quarter car's response to a road Z_r at s = i 2 pi f (Eqs. 18-19):
//   (m_s s^2 + c_s s + k_s) Z_s = (c_s s + k_s) Z_us
//   (m_us s^2 + (c_s + c_us) s + k_s + k_us) Z_us = (c_s s + k_s) Z_s + R Z_r
// R = k_us + c_us s when the tyre damps z_us' - z_r' (relative), k_us when it damps z_us'
// (hub); the tyre load is R Z_r - (k_us + c_us s) Z_us under both laws.
struct QuarterCarResponse {
  std::complex<double> sprung_acceleration, tyre_load;  // per unit Z_r
};

QuarterCarResponse closed_form_response(double frequency, bool relative) {
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * frequency);
  const std::complex<double> suspension = kCs * s + kKs;
  const std::complex<double> body = kMs * s * s + suspension;
  const std::complex<double> wheel = kMus * s * s + (kCs + kCus) * s + kKs + kKus;
  const std::complex<double> road = relative ? kKus + kCus * s : std::complex<double>(kKus);
  const std::complex<double> zus = road / (wheel - suspension * suspension / body);
  return {s * s * zus * suspension / body, road - (kKus + kCus * s) * zus};
}

// Amplitude and phase of a recorded output against sin(2 pi f t), by projection on sin and
// cos over [t_from, t_to], a whole number of periods and of output intervals (the discrete
// projection of a sinusoid is then exact).
std::complex<double> phasor(const testing::SimulationRun& run, const std::string& output,
                            double frequency, double t_from) {
  const int column = run.output(output);
  const double omega = 2.0 * std::numbers::pi * frequency;
  std::complex<double> sum = 0.0;
  int count = 0;
  const auto& times = run.recorder.times;
  for (std::size_t i = 0; i + 1 < times.size(); ++i) {
    if (times[i] < t_from - 1e-9) continue;
    sum += run.recorder.rows[i][column] * std::polar(1.0, -omega * times[i]);
    ++count;
  }
  // a sin(w t + p) projects on exp(-i w t) as a e^{i p} / (2 i) per sample.
  return sum * std::complex<double>(0.0, 2.0) / static_cast<double>(count);
}

TEST(QuarterCar, LinearModelMatchesTheClosedFormFrequencyResponseUnderBothTyreLaws) {
  // The slowest mode decays as exp(-0.89 t): from 22 s on the start transient is below
  // 3e-9 of the road. Tight tolerances leave the integration error below 1e-7.
  constexpr double kTo = 24.0, kFrom = 22.0, kAmplitude = 0.01;
  for (const bool relative : {true, false}) {
    for (double frequency : {1.0, 3.5, 10.0}) {
      LoadOptions options;
      options.overrides = {{"road.kind", "sine"},
                           {"road.amplitude", "10 mm"},
                           {"road.frequency", fmt::format("{} Hz", frequency)},
                           {"tyre_damping_on", relative ? "relative" : "hub"}};
      options.t_end = kTo;
      Model model = load_model(kModels + "linear.yaml", options);
      model.settings.rtol = 1e-10;
      model.settings.atol = 1e-12;
      const testing::SimulationRun run = testing::simulate_model(std::move(model));
      const QuarterCarResponse expected = closed_form_response(frequency, relative);
      const std::string law = relative ? "relative" : "hub";
      for (const auto& [output, gain] : {std::pair{"sprung_acc", expected.sprung_acceleration},
                                         std::pair{"tyre_load", expected.tyre_load}}) {
        const std::complex<double> measured = phasor(run, output, frequency, kFrom) / kAmplitude;
        EXPECT_NEAR(std::abs(measured) / std::abs(gain), 1.0, 1e-5)
            << output << ", " << law << ", " << frequency << " Hz";
        EXPECT_NEAR(std::arg(measured / gain), 0.0, 1e-5)
            << output << ", " << law << ", " << frequency << " Hz";
      }
    }
  }
}

// The two tyre laws differ by the c_us z_r' the road feeds through the tyre: the hub law's
// response is |k_us / (k_us + c_us s)| of the relative law's (what vehicle.tyre_vertical's
// description quotes: 2 %, 19 % and 57 % low at 1, 3.5 and 10 Hz).
TEST(QuarterCar, HubDampingLosesTheRoadRateTermOfEq19) {
  for (const auto& [frequency, shortfall] :
       {std::pair{1.0, 0.02}, std::pair{3.5, 0.19}, std::pair{10.0, 0.57}}) {
    const double ratio = std::abs(closed_form_response(frequency, false).sprung_acceleration) /
                         std::abs(closed_form_response(frequency, true).sprung_acceleration);
    EXPECT_NEAR(1.0 - ratio, shortfall, 0.005) << frequency << " Hz";
  }
}

TEST(QuarterCar, StartsAtStaticEquilibriumWithItsSpringPreloadTrimmedToTheBodysWeight) {
  // The trim holds the spring at its installed length (s = 0): its preload carries the
  // body, -m_s g (a tension), and the tyre is compressed by the whole weight over k_us.
  const Model model = load_model(kModels + "linear.yaml");
  System system(model);
  std::vector<double> y = system.start_y();
  const EquilibriumReport report = solve_static_equilibrium(system, 0.0, y);
  // spring.s, tyre.d0, the road's height and rate, the preload
  EXPECT_EQ(report.unknowns, 5);
  ASSERT_EQ(report.trimmed.size(), 1u);
  EXPECT_EQ(report.trimmed[0].name, "spring.preload");
  EXPECT_NEAR(report.trimmed[0].value, -kMs * 9.80665, 1e-9 * kMs * 9.80665);
  EXPECT_EQ(report.trimmed[0].unit, "N");
  for (int i = 0; i < system.size(); ++i) {
    if (system.variable_name(i) == "spring.s") {
      EXPECT_NEAR(y[i], 0.0, 1e-12);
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

// First harmonic amplitude of `column` at `frequency` over t >= start.
double harmonic_amplitude(const testing::SimulationRun& run, const std::string& column,
                          double frequency, double start) {
  const auto values = run.column(column);
  const auto& t = run.recorder.times;
  double mean = 0.0;
  int count = 0;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if (t[i] < start - 1e-9) continue;
    mean += values[i];
    ++count;
  }
  mean /= count;
  std::complex<double> sum(0.0);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if (t[i] < start - 1e-9) continue;
    sum += (values[i] - mean) * std::polar(1.0, -2.0 * std::numbers::pi * frequency * t[i]);
  }
  return 2.0 * std::abs(sum) / count;
}

TEST(QuarterCar, ProposedDamperIsALockedOilColumnUntilTheRoadCracksItsCheckValves) {
  // Valves shut, the damper is the oil column E A_rod^2 / (V_r + V_c) = 1.24 MN/m in
  // parallel with k_s, and the body rides on the tyre. The chamber pressures swing by
  // p = E A_rod z / V and the valves crack at p = 0.5 MPa, a stroke of 0.285 mm, which a
  // 2 Hz road reaches at the amplitude 0.285 mm / |stroke / road| of this locked car.
  const double piston = std::numbers::pi / 4.0 * 0.06 * 0.06;
  const double annulus = std::numbers::pi / 4.0 * (0.06 * 0.06 - 0.03 * 0.03);
  const double rod = piston - annulus;
  const double volume = 2.0 * 50e-6 + (piston + annulus) * 0.1;
  const Fluid fluid;
  const double p = 7e6, atmosphere = 101325.0;
  const double liquid = std::exp(-(p - atmosphere) / fluid.bulk_modulus);
  const double bulk = (liquid + fluid.air_fraction * atmosphere / p) /
                      (liquid / fluid.bulk_modulus + fluid.air_fraction * atmosphere / (p * p));
  const double column = bulk * rod * rod / volume;
  const double cracking_stroke = 0.5e6 * rod / column;
  const double frequency = 2.0;
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * frequency);
  const double k = column + kKs;
  // The tyre damps its deflection rate (Eq. 19):
  // [m_s s^2 + k, -k; -k, m_us s^2 + c_us s + k + k_us] [x_s; x_u] = [0; (k_us + c_us s) z_r]
  const std::complex<double> body = kMs * s * s + k;
  const std::complex<double> wheel = kMus * s * s + kCus * s + k + kKus;
  const std::complex<double> x_u = (kKus + kCus * s) / (wheel - k * k / body);
  const double gain = std::abs(k / body * x_u - x_u);
  const double onset = cracking_stroke / gain;
  EXPECT_NEAR(onset, 1.62e-3, 0.05e-3);

  auto drive = [&](double amplitude) {
    LoadOptions options;
    options.overrides = {{"road.kind", "sine"},
                         {"road.amplitude", fmt::format("{:.9g} m", amplitude)},
                         {"road.frequency", fmt::format("{} Hz", frequency)}};
    options.t_end = 8.0;
    return testing::simulate_file("models/quarter_car/proposed_hpd.yaml", options);
  };
  auto open_after = [](const testing::SimulationRun& run, double start) {
    bool open = false;
    for (const char* valve : {"q_cv1", "q_cv2", "q_cv3", "q_cv4"}) {
      const auto flow = run.column(valve);
      for (std::size_t i = 0; i < flow.size(); ++i) {
        if (run.recorder.times[i] >= start && flow[i] != 0.0) open = true;
      }
    }
    return open;
  };
  const testing::SimulationRun below = drive(0.7 * onset);
  EXPECT_FALSE(open_after(below, 0.0));
  const double stroke = harmonic_amplitude(below, "susp_travel", frequency, 4.0);
  EXPECT_NEAR(stroke, gain * 0.7 * onset, 0.02 * stroke);
  EXPECT_NEAR(harmonic_amplitude(below, "damper_force", frequency, 4.0) / stroke, column,
              0.01 * column);
  EXPECT_TRUE(open_after(drive(1.3 * onset), 4.0));
}

}  // namespace
}  // namespace hpsim
