#include "framework/analysis/comfort.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace hpsim {

namespace {

using Complex = std::complex<double>;

// b(s) / a(s) with b, a of degree <= 2: {s^2, s, 1} coefficients.
struct AnalogBiquad {
  double b2, b1, b0, a2, a1, a0;
};

const char* name_of(Weighting weighting) { return weighting == Weighting::kWk ? "Wk" : "Wd"; }

std::vector<AnalogBiquad> factors(Weighting weighting) {
  const double q12 = 1.0 / std::sqrt(2.0);
  auto w = [](double f) { return 2.0 * std::numbers::pi * f; };
  const bool vertical = weighting == Weighting::kWk;
  const double f3 = vertical ? 12.5 : 2.0, f4 = f3, q4 = 0.63;
  std::vector<AnalogBiquad> result = {
      {1.0, 0.0, 0.0, 1.0, w(0.4) / q12, w(0.4) * w(0.4)},
      {0.0, 0.0, w(100.0) * w(100.0), 1.0, w(100.0) / q12, w(100.0) * w(100.0)},
      {0.0, 1.0 / w(f3), 1.0, 1.0 / (w(f4) * w(f4)), 1.0 / (q4 * w(f4)), 1.0},
  };
  if (vertical) {
    result.push_back(
        {1.0, w(2.37) / 0.91, w(2.37) * w(2.37), 1.0, w(3.35) / 0.91, w(3.35) * w(3.35)});
  }
  return result;
}

Complex response(const std::vector<AnalogBiquad>& factors, double frequency) {
  const Complex s(0.0, 2.0 * std::numbers::pi * frequency);
  Complex gain = 1.0;
  for (const AnalogBiquad& h : factors) {
    gain *= (h.b2 * s * s + h.b1 * s + h.b0) / (h.a2 * s * s + h.a1 * s + h.a0);
  }
  return gain;
}

// In-place radix-2 FFT of a power-of-two length: X_k = sum_j x_j exp(-+2 pi i jk/n), the
// sign + for the inverse (unscaled).
void fft(std::vector<Complex>& data, bool inverse) {
  const std::size_t n = data.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(data[i], data[j]);
  }
  for (std::size_t length = 2; length <= n; length <<= 1) {
    const double angle = (inverse ? 2.0 : -2.0) * std::numbers::pi / static_cast<double>(length);
    const Complex step(std::cos(angle), std::sin(angle));
    for (std::size_t start = 0; start < n; start += length) {
      Complex twiddle = 1.0;
      for (std::size_t k = 0; k < length / 2; ++k) {
        const Complex even = data[start + k];
        const Complex odd = data[start + k + length / 2] * twiddle;
        data[start + k] = even + odd;
        data[start + k + length / 2] = even - odd;
        twiddle *= step;
      }
    }
  }
}

// The weighting's impulse response decays at the 0.4 Hz high pass's rate w1 / (2 Q1) =
// 1.8 /s, to below 1e-20 of its peak in this time: zeros this long after the signal keep
// the circular convolution of the FFT from wrapping the response to its end onto its start.
constexpr double kDecayTime = 30.0;  // s

// The least Nyquist frequency: see the sampling rule in comfort.hpp.
constexpr double kBandTop = 50.0;  // Hz

}  // namespace

double weighting_gain(Weighting weighting, double frequency) {
  return std::abs(response(factors(weighting), frequency));
}

void check_weighting_interval(Weighting weighting, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument(fmt::format(
        "ISO 2631-1 {} weighting: the sample interval {:g} s is not a positive duration",
        name_of(weighting), dt));
  }
  const double nyquist = 0.5 / dt;
  // The relative slack keeps an interval measured from sample times (10 ms to rounding)
  // from being refused.
  if (nyquist < kBandTop * (1.0 - 1e-9)) {
    throw std::invalid_argument(fmt::format(
        "ISO 2631-1 {} weighting of samples {:g} ms apart: their Nyquist frequency {:g} Hz is "
        "below {:g} Hz, the least the weighting needs (the samples must hold 0.5-{:g} Hz of the "
        "0.5-80 Hz band the standard weights); record the output at most {:g} ms apart",
        name_of(weighting), 1e3 * dt, nyquist, kBandTop, kBandTop, 1e3 * 0.5 / kBandTop));
  }
}

std::vector<double> apply_weighting(Weighting weighting, const std::vector<double>& signal,
                                    double dt) {
  check_weighting_interval(weighting, dt);
  const std::size_t n = signal.size();
  std::size_t length = 1;
  while (length < n + static_cast<std::size_t>(std::ceil(kDecayTime / dt))) length <<= 1;
  std::vector<Complex> spectrum(length, 0.0);
  for (std::size_t i = 0; i < n; ++i) spectrum[i] = signal[i];
  fft(spectrum, false);
  const std::vector<AnalogBiquad> weighting_factors = factors(weighting);
  const double resolution = 1.0 / (static_cast<double>(length) * dt);  // Hz per bin
  for (std::size_t k = 0; k <= length / 2; ++k) {
    const Complex gain = response(weighting_factors, static_cast<double>(k) * resolution);
    if (k == 0 || k == length / 2) {
      // Their own mirror images: a real output needs a real factor there.
      spectrum[k] *= gain.real();
    } else {
      spectrum[k] *= gain;
      spectrum[length - k] *= std::conj(gain);
    }
  }
  fft(spectrum, true);
  std::vector<double> output(n);
  for (std::size_t i = 0; i < n; ++i) output[i] = spectrum[i].real() / static_cast<double>(length);
  return output;
}

double vibration_dose_value(const std::vector<double>& signal, double dt) {
  double sum = 0.0;
  for (double value : signal) sum += value * value * value * value * dt;
  return std::pow(sum, 0.25);
}

}  // namespace hpsim
