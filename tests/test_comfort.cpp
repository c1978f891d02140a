// ISO 2631-1 weightings: the digital filters follow the analog weightings, and the
// weightings have the standard's shape.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/analysis/comfort.hpp"
#include "study/study.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

// Steady-state gain of the weighting applied to a sine of `frequency` sampled `dt` apart.
double digital_gain(Weighting weighting, double frequency, double dt) {
  const int settle = static_cast<int>(30.0 / dt), measure = static_cast<int>(20.0 / dt);
  std::vector<double> signal(settle + measure);
  for (std::size_t i = 0; i < signal.size(); ++i) {
    signal[i] = std::sin(2.0 * std::numbers::pi * frequency * i * dt);
  }
  const std::vector<double> weighted = apply_weighting(weighting, signal, dt);
  double squares = 0.0;
  for (int i = settle; i < settle + measure; ++i) squares += weighted[i] * weighted[i];
  return std::sqrt(2.0 * squares / measure);
}

// Up to 0.8 times the Nyquist frequency, also at the coarsest interval allowed (10 ms),
// within the 2 % that 20 s of a sine at 0.5 Hz (10 periods) leaves to the RMS estimate.
TEST(Comfort, DigitalWeightingsFollowTheAnalogOnes) {
  for (Weighting weighting : {Weighting::kWk, Weighting::kWd}) {
    for (double dt : {1e-3, 1e-2}) {
      for (double frequency : {0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 40.0, 63.0, 400.0}) {
        if (frequency > 0.8 * 0.5 / dt) continue;
        const double analog = weighting_gain(weighting, frequency);
        EXPECT_NEAR(digital_gain(weighting, frequency, dt), analog, 0.02 * analog)
            << frequency << " Hz, dt " << dt;
      }
    }
  }
}

TEST(Comfort, WeightingsHaveTheStandardShape) {
  // ISO 2631-1 tables of the weighting factors (x 1000): Wk 1 Hz 482, 4 Hz 967,
  // 6.3 Hz 1054, 8 Hz 1036; Wd 1 Hz 1011, 8 Hz 253. The tables round to 3 digits.
  EXPECT_NEAR(weighting_gain(Weighting::kWk, 1.0), 0.482, 0.005);
  EXPECT_NEAR(weighting_gain(Weighting::kWk, 4.0), 0.967, 0.005);
  EXPECT_NEAR(weighting_gain(Weighting::kWk, 6.3), 1.054, 0.005);
  EXPECT_NEAR(weighting_gain(Weighting::kWk, 8.0), 1.036, 0.005);
  EXPECT_LT(weighting_gain(Weighting::kWk, 0.1), 0.1);  // the high pass at 0.4 Hz
  EXPECT_NEAR(weighting_gain(Weighting::kWd, 1.0), 1.011, 0.005);
  EXPECT_NEAR(weighting_gain(Weighting::kWd, 8.0), 0.253, 0.005);  // falls as 2 Hz / f
}

TEST(Comfort, VibrationDoseValueOfASine) {
  // VDV of A sin(wt) over T whole periods: A (3T/8)^(1/4).
  const double dt = 1e-4, amplitude = 2.0, duration = 10.0;
  std::vector<double> signal(static_cast<std::size_t>(duration / dt));
  for (std::size_t i = 0; i < signal.size(); ++i)
    signal[i] = amplitude * std::sin(2 * M_PI * 5.0 * i * dt);
  EXPECT_NEAR(vibration_dose_value(signal, dt), amplitude * std::pow(3.0 * duration / 8.0, 0.25),
              1e-4);
}

double weighted_rms(Weighting weighting, const std::vector<double>& signal, double dt) {
  const std::vector<double> weighted = apply_weighting(weighting, signal, dt);
  double squares = 0.0;
  for (double value : weighted) squares += value * value;
  return std::sqrt(squares / static_cast<double>(weighted.size()));
}

// Every `step`-th sample: what the simulator records at an output interval `step` times
// as long (it samples the solution, it does not average it).
std::vector<double> every(const std::vector<double>& signal, std::size_t step) {
  std::vector<double> kept;
  for (std::size_t i = 0; i < signal.size(); i += step) kept.push_back(signal[i]);
  return kept;
}

// Twelve sines, 0.5-20 Hz, with fixed amplitudes and phases, sampled `dt` apart for 20 s.
std::vector<double> sum_of_sines(double dt) {
  std::vector<double> signal(static_cast<std::size_t>(std::lround(20.0 / dt)));
  for (std::size_t i = 0; i < signal.size(); ++i) {
    const double t = static_cast<double>(i) * dt;
    for (int k = 0; k < 12; ++k) {
      const double frequency = 0.5 * std::pow(40.0, k / 11.0);
      signal[i] += (0.3 + 0.05 * k) * std::sin(2.0 * std::numbers::pi * frequency * t + 0.7 * k);
    }
  }
  return signal;
}

// The weighted value at a coarse output interval against the 1 ms one, where ISO 2631-1's
// band-limiting low pass at 100 Hz lies above the Nyquist frequency (from 5 ms on). The
// weighting of the samples' content is exact, so the sines (all below 20 Hz) agree to
// rounding and the start transient; the quarter car's body acceleration, which has content
// above 50 Hz that coarser samples alias, within 0.5 % in RMS and VDV.
TEST(Comfort, WeightedValuesAtCoarseIntervalsMatchTheMillisecondOnes) {
  const auto run = testing::simulate_file("models/quarter_car/linear.yaml");
  ASSERT_NEAR(run.recorder.times[1] - run.recorder.times[0], 1e-3, 1e-12);
  const std::vector<double> quarter_car = run.column("sprung_acc");
  for (Weighting weighting : {Weighting::kWk, Weighting::kWd}) {
    const double car_rms = weighted_rms(weighting, quarter_car, 1e-3);
    const double car_vdv =
        vibration_dose_value(apply_weighting(weighting, quarter_car, 1e-3), 1e-3);
    const double sines_rms = weighted_rms(weighting, sum_of_sines(1e-3), 1e-3);
    for (std::size_t step : {2, 5, 8, 10}) {
      const double dt = 1e-3 * static_cast<double>(step);
      const std::vector<double> coarse = every(quarter_car, step);
      EXPECT_NEAR(weighted_rms(weighting, coarse, dt), car_rms, 0.005 * car_rms)
          << "quarter car, " << step << " ms";
      EXPECT_NEAR(vibration_dose_value(apply_weighting(weighting, coarse, dt), dt), car_vdv,
                  0.005 * car_vdv)
          << "quarter car VDV, " << step << " ms";
      EXPECT_NEAR(weighted_rms(weighting, sum_of_sines(dt), dt), sines_rms, 1e-3 * sines_rms)
          << "sines, " << step << " ms";
    }
  }
}

// The message of the std::invalid_argument that weighting samples `dt` apart throws.
std::string refusal(Weighting weighting, double dt) {
  try {
    apply_weighting(weighting, std::vector<double>(100, 1.0), dt);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  ADD_FAILURE() << "no refusal at dt = " << dt;
  return "";
}

void expect_words(const std::string& message, const std::vector<std::string>& words) {
  for (const std::string& word : words) {
    EXPECT_NE(message.find(word), std::string::npos) << "no '" << word << "' in: " << message;
  }
}

TEST(Comfort, RefusesIntervalsTooCoarseForTheWeighting) {
  // The samples must hold 0.5-50 Hz: dt <= 10 ms. At 50 Hz Wk is down to a quarter.
  EXPECT_NEAR(weighting_gain(Weighting::kWk, 50.0), 0.246, 0.005);
  expect_words(refusal(Weighting::kWk, 0.02), {"Wk", "20 ms apart", "Nyquist frequency 25 Hz",
                                               "below 50 Hz", "0.5-50 Hz", "at most 10 ms"});
  expect_words(refusal(Weighting::kWd, 0.0125), {"Wd", "Nyquist frequency 40 Hz"});
  expect_words(refusal(Weighting::kWk, 0.0), {"not a positive duration"});
  expect_words(refusal(Weighting::kWd, -1e-3), {"not a positive duration"});
  for (Weighting weighting : {Weighting::kWk, Weighting::kWd}) {
    const std::vector<double> weighted =
        apply_weighting(weighting, sum_of_sines(0.01), 0.01 * (1.0 + 1e-12));
    for (double value : weighted) ASSERT_TRUE(std::isfinite(value));
  }
}

TEST(Comfort, AStudyMetricAtTooCoarseAnIntervalFailsItsCase) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("hpsim_comfort_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  {
    std::ofstream model(folder / "model.yaml");
    model << "components:\n"
             "  wave: {type: signal.sine, amplitude: 1, frequency: 2 Hz}\n"
             "outputs: {a: wave.y}\n"
             "simulation: {t_end: 4 s, output_interval: 40 ms}\n";
  }
  const Study study = load_study_from_string(
      "study: coarse\n"
      "variants: [{name: only, model: model.yaml}]\n"
      "metrics: [{name: comfort, output: a, statistic: wk_rms}]\n",
      (folder / "study.yaml").string());
  const CaseResult result = run_case(study, study.cases().at(0), (folder / "out").string());
  EXPECT_FALSE(result.ok);
  expect_words(result.error, {"metric 'comfort'", "40 ms apart", "Nyquist frequency 12.5 Hz"});
  EXPECT_FALSE(std::filesystem::exists(folder / "out" / "cases" / "only" / "result.csv"))
      << "refused before the run";
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace hpsim
