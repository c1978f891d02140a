#include "framework/comfort.hpp"

#include <cmath>
#include <numbers>

namespace hpsim {

namespace {

// b(s) / a(s) with b, a of degree <= 2: {s^2, s, 1} coefficients.
struct AnalogBiquad {
  double b2, b1, b0, a2, a1, a0;
  double warp_frequency;  // Hz: where the bilinear transform is exact
};

struct DigitalBiquad {
  double b0, b1, b2, a1, a2;  // a0 = 1
};

std::vector<AnalogBiquad> factors(Weighting weighting) {
  const double q12 = 1.0 / std::sqrt(2.0);
  auto w = [](double f) { return 2.0 * std::numbers::pi * f; };
  const bool vertical = weighting == Weighting::kWk;
  const double f3 = vertical ? 12.5 : 2.0, f4 = f3, q4 = 0.63;
  std::vector<AnalogBiquad> result = {
      {1.0, 0.0, 0.0, 1.0, w(0.4) / q12, w(0.4) * w(0.4), 0.4},
      {0.0, 0.0, w(100.0) * w(100.0), 1.0, w(100.0) / q12, w(100.0) * w(100.0), 100.0},
      {0.0, 1.0 / w(f3), 1.0, 1.0 / (w(f4) * w(f4)), 1.0 / (q4 * w(f4)), 1.0, f4},
  };
  if (vertical) {
    result.push_back(
        {1.0, w(2.37) / 0.91, w(2.37) * w(2.37), 1.0, w(3.35) / 0.91, w(3.35) * w(3.35), 3.0});
  }
  return result;
}

DigitalBiquad discretize(const AnalogBiquad& h, double dt) {
  const double w0 = 2.0 * std::numbers::pi * h.warp_frequency;
  const double k = w0 / std::tan(w0 * dt / 2.0);  // s = k (1 - 1/z) / (1 + 1/z)
  const double k2 = k * k;
  const double a0 = h.a2 * k2 + h.a1 * k + h.a0;
  return {(h.b2 * k2 + h.b1 * k + h.b0) / a0, (2.0 * h.b0 - 2.0 * h.b2 * k2) / a0,
          (h.b2 * k2 - h.b1 * k + h.b0) / a0, (2.0 * h.a0 - 2.0 * h.a2 * k2) / a0,
          (h.a2 * k2 - h.a1 * k + h.a0) / a0};
}

}  // namespace

double weighting_gain(Weighting weighting, double frequency) {
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * frequency);
  std::complex<double> gain = 1.0;
  for (const AnalogBiquad& h : factors(weighting)) {
    gain *= (h.b2 * s * s + h.b1 * s + h.b0) / (h.a2 * s * s + h.a1 * s + h.a0);
  }
  return std::abs(gain);
}

std::vector<double> apply_weighting(Weighting weighting, const std::vector<double>& signal,
                                    double dt) {
  std::vector<double> output = signal;
  for (const AnalogBiquad& analog : factors(weighting)) {
    const DigitalBiquad d = discretize(analog, dt);
    double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0;
    for (double& value : output) {
      const double x0 = value;
      const double y0 = d.b0 * x0 + d.b1 * x1 + d.b2 * x2 - d.a1 * y1 - d.a2 * y2;
      x2 = x1;
      x1 = x0;
      y2 = y1;
      y1 = y0;
      value = y0;
    }
  }
  return output;
}

double vibration_dose_value(const std::vector<double>& signal, double dt) {
  double sum = 0.0;
  for (double value : signal) sum += value * value * value * value * dt;
  return std::pow(sum, 0.25);
}

}  // namespace hpsim
