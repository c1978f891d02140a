// ISO 2631-1 weightings: the digital filters follow the analog weightings, and the
// weightings have the standard's shape.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/comfort.hpp"

namespace hpsim {
namespace {

// Steady-state gain of the digital filter for a sine of `frequency`, sampled at 1 kHz.
double digital_gain(Weighting weighting, double frequency) {
  const double dt = 1e-3;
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

TEST(Comfort, DigitalWeightingsFollowTheAnalogOnes) {
  for (Weighting weighting : {Weighting::kWk, Weighting::kWd}) {
    for (double frequency : {0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0}) {
      const double analog = weighting_gain(weighting, frequency);
      EXPECT_NEAR(digital_gain(weighting, frequency), analog, 0.02 * analog) << frequency << " Hz";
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

}  // namespace
}  // namespace hpsim
