// The continuous signal blocks against closed forms: low-pass and second-order step
// responses, and gain, sum and saturation on a known input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

using testing::simulate_text;

TEST(SignalBlocks, LowPassStepResponseIsTheExponential) {
  // T y' + y = k u with u a unit step at t = 0.1 s: y = k (1 - exp(-(t - 0.1)/T)).
  const auto run = simulate_text(R"(
components:
  u: {type: signal.step, height: 1, time: 0.1 s}
  filter: {type: signal.low_pass, cutoff: 2 Hz, gain: 3}
connections:
  - [u.y, filter.u]
outputs: {y: filter.y}
simulation: {t_end: 1 s, output_interval: 10 ms, rtol: 1e-10, atol: 1e-12}
)");
  const double time_constant = 1.0 / (2.0 * std::numbers::pi * 2.0);
  const auto y = run.column("y");
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double t = run.recorder.times[i];
    const double expected = t < 0.1 ? 0.0 : 3.0 * (1.0 - std::exp(-(t - 0.1) / time_constant));
    EXPECT_NEAR(y[i], expected, 1e-7) << "t = " << t;
  }
}

TEST(SignalBlocks, SecondOrderStepResponseIsTheUnderdampedClosedForm) {
  // y'' + 2 z w y' + w^2 y = k w^2 u, unit step at 0: y = k (1 - e^(-z w t) (cos(wd t) +
  // z/sqrt(1 - z^2) sin(wd t))), wd = w sqrt(1 - z^2).
  const auto run = simulate_text(R"(
components:
  u: {type: signal.step, height: 1, time: 0 s}
  filter: {type: signal.second_order, frequency: 1.5 Hz, damping: 0.3, gain: 2}
connections:
  - [u.y, filter.u]
outputs: {y: filter.y}
simulation: {t_end: 2 s, output_interval: 10 ms, rtol: 1e-10, atol: 1e-12}
)");
  const double w = 2.0 * std::numbers::pi * 1.5, z = 0.3, wd = w * std::sqrt(1.0 - z * z);
  const auto y = run.column("y");
  for (std::size_t i = 1; i < y.size(); ++i) {
    const double t = run.recorder.times[i];
    const double expected =
        2.0 * (1.0 - std::exp(-z * w * t) *
                         (std::cos(wd * t) + z / std::sqrt(1.0 - z * z) * std::sin(wd * t)));
    EXPECT_NEAR(y[i], expected, 1e-6) << "t = " << t;
  }
}

TEST(SignalBlocks, GainSumAndSaturationOnASine) {
  // y = clamp(2 sin(w t) - 0.5, -1, 1) through gain, sum and saturation.
  const auto run = simulate_text(R"(
components:
  wave: {type: signal.sine, amplitude: 1, frequency: 1 Hz}
  offset: {type: signal.constant, value: 0.5}
  double: {type: signal.gain, gain: 2}
  difference: {type: signal.sum, weights: [1, -1]}
  limit: {type: signal.saturation, lower: -1, upper: 1}
connections:
  - [wave.y, double.u]
  - [double.y, difference.u1]
  - [offset.y, difference.u2]
  - [difference.y, limit.u]
outputs: {sum: difference.y, y: limit.y}
simulation: {t_end: 1 s, output_interval: 5 ms, rtol: 1e-8, atol: 1e-10}
)");
  const auto sum = run.column("sum"), y = run.column("y");
  bool clipped_high = false, clipped_low = false;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double t = run.recorder.times[i];
    const double expected = 2.0 * std::sin(2.0 * std::numbers::pi * t) - 0.5;
    EXPECT_NEAR(sum[i], expected, 1e-8);  // interpolated between steps
    EXPECT_NEAR(y[i], std::clamp(expected, -1.0, 1.0), 1e-8);
    clipped_high = clipped_high || y[i] == 1.0;
    clipped_low = clipped_low || y[i] == -1.0;
  }
  EXPECT_TRUE(clipped_high && clipped_low);
}

}  // namespace
}  // namespace hpsim
