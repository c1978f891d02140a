#include "components/vehicle/road_profile.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "components/common/random.hpp"

namespace hpsim {

double isotropic_coherence(double n, double spacing) {
  // z K1(z) ~ sqrt(pi z / 2) exp(-z): below the smallest double beyond z = 700.
  const double z = 2.0 * std::numbers::pi * n * spacing;
  if (z > 700.0) return 0.0;
  return z > 0.0 ? z * std::cyl_bessel_k(1.0, z) : 1.0;
}

void HarmonicSum::add(double amplitude, double omega, double phase) {
  amplitude_.push_back(amplitude);
  omega_.push_back(omega);
  phase_.push_back(phase);
}

void HarmonicSum::add_coherent(double amplitude, double omega, double own_phase,
                               double partner_phase, double gamma) {
  const std::complex<double> share = gamma * std::polar(1.0, partner_phase) +
                                     std::sqrt(1.0 - gamma * gamma) * std::polar(1.0, own_phase);
  add(amplitude * std::abs(share), omega, std::arg(share));
}

RoadPoint HarmonicSum::at(double t) const {
  RoadPoint point;
  for (std::size_t i = 0; i < amplitude_.size(); ++i) {
    const double angle = omega_[i] * t + phase_[i];
    point.height += amplitude_[i] * std::cos(angle);
    point.rate -= amplitude_[i] * omega_[i] * std::sin(angle);
  }
  return point;
}

Cubic Cubic::shifted(double by) const {
  // The Taylor coefficients at `by`: the value, the slope, half the curvature, c3.
  return {{(*this)(by), c[1] + by * (2.0 * c[2] + 3.0 * by * c[3]), c[2] + 3.0 * by * c[3], c[3]}};
}

Cubic Cubic::operator-(const Cubic& other) const {
  return {{c[0] - other.c[0], c[1] - other.c[1], c[2] - other.c[2], c[3] - other.c[3]}};
}

std::array<RoadPoint, 2> LagChain::series(const Cubic& input, std::array<double, 2> start,
                                          double tau) const {
  // x_{m+1} = (-r x_m + f_m) / (m + 1), f_m the stage's input's coefficients. With r tau <=
  // 1/2 the terms past the input's fall faster than 2^-m / m!: 18 leave less than 1e-21.
  constexpr int kTerms = 18;
  std::array<RoadPoint, 2> result{};
  std::array<double, 2> coefficient = start;
  double power = 1.0, lower = 0.0;  // tau^m and m tau^(m-1)
  for (int m = 0; m <= kTerms; ++m) {
    for (int s = 0; s < stages_; ++s) {
      result[s].height += coefficient[s] * power;
      result[s].rate += coefficient[s] * lower;
    }
    const double drive = m < 4 ? input.c[m] : 0.0;
    if (stages_ > 1) {
      coefficient[1] = (-rates_[1] * coefficient[1] + gains_[1] * coefficient[0]) / (m + 1);
    }
    coefficient[0] = (-rates_[0] * coefficient[0] + gains_[0] * drive) / (m + 1);
    lower = (m + 1) * power;
    power *= tau;
  }
  return result;
}

std::array<RoadPoint, 2> LagChain::at(const Cubic& input, std::array<double, 2> start,
                                      double tau) const {
  const double fastest = std::max(rates_[0], stages_ > 1 ? rates_[1] : 0.0);
  const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * fastest * tau)));
  const double h = tau / steps;
  Cubic drive = input;
  for (int step = 1; step < steps; ++step) {
    const std::array<RoadPoint, 2> end = series(drive, start, h);
    start = {end[0].height, end[1].height};
    drive = drive.shifted(h);
  }
  return series(drive, start, h);
}

double FilteredNoise::sample(long long j) const {
  if (j <= 0) return 0.0;
  const auto index = static_cast<std::size_t>(j - 1);
  while (samples_.size() <= index) {
    // A standard normal number by Box-Muller from two uniforms of (seed, index).
    const std::uint64_t i = samples_.size();
    const double u1 = uniform_from(seed_, 2 * i), u2 = uniform_from(seed_, 2 * i + 1);
    samples_.push_back(std::sqrt(-2.0 * std::log(1.0 - u1)) *
                       std::cos(2.0 * std::numbers::pi * u2));
  }
  return samples_[index];
}

Cubic FilteredNoise::noise(std::size_t k) const {
  // The Catmull-Rom cubic through the samples k-1 .. k+2.
  const auto j = static_cast<long long>(k);
  const double w0 = sample(j - 1), w1 = sample(j), w2 = sample(j + 1), w3 = sample(j + 2);
  const double p = period_;
  return {{w1, 0.5 * (w2 - w0) / p, 0.5 * (2 * w0 - 5 * w1 + 4 * w2 - w3) / (p * p),
           0.5 * (-w0 + 3 * w1 - 3 * w2 + w3) / (p * p * p)}};
}

double FilteredNoise::height_at_sample(std::size_t k) const {
  while (heights_.size() <= k) {
    const std::size_t last = heights_.size();
    heights_.push_back(
        last == 0 ? 0.0 : filter_.at(noise(last - 1), {heights_.back(), 0.0}, period_)[0].height);
  }
  return heights_[k];
}

RoadPoint FilteredNoise::at(double t) const {
  if (t <= 0.0) return {};
  const auto k = static_cast<std::size_t>(t / period_);
  const double tau = t - static_cast<double>(k) * period_;
  return filter_.at(noise(k), {height_at_sample(k), 0.0}, tau)[0];
}

RoadPoint CoherentFilteredNoise::coherent_part(std::size_t k, double tau) const {
  const auto start = [&](std::size_t j) -> std::array<double, 2> {
    return {partner_.height_at_sample(j) - own_.height_at_sample(j), coherent_[j]};
  };
  const auto drive = [&](std::size_t j) { return partner_.noise(j) - own_.noise(j); };
  while (coherent_.size() <= k) {
    const std::size_t last = coherent_.size();
    coherent_.push_back(
        last == 0 ? 0.0 : chain_.at(drive(last - 1), start(last - 1), own_.period())[1].height);
  }
  return chain_.at(drive(k), start(k), tau)[1];
}

RoadPoint CoherentFilteredNoise::at(double t) const {
  if (t <= 0.0) return {};
  const auto k = static_cast<std::size_t>(t / own_.period());
  const double tau = t - static_cast<double>(k) * own_.period();
  const RoadPoint own = own_.at(t), coherent = coherent_part(k, tau);
  return {own.height + coherent.height, own.rate + coherent.rate};
}

RoadPoint Obstacle::at(double t) const {
  const double tau = t - start_;
  if (tau <= 0.0 || tau >= duration_) return {};
  const double pi = std::numbers::pi;
  if (shape_ == Shape::kCosineBump) {
    const double s = tau / duration_;
    return {0.5 * height_ * (1.0 - std::cos(2.0 * pi * s)),
            0.5 * height_ * 2.0 * pi / duration_ * std::sin(2.0 * pi * s)};
  }
  // The edge up over [0, edge], down over [duration - edge, duration].
  const auto half_cosine = [&](double into_edge, double sign) {
    const double s = into_edge / edge_;
    return RoadPoint{0.5 * height_ * (1.0 - sign * std::cos(pi * s)),
                     sign * 0.5 * height_ * pi / edge_ * std::sin(pi * s)};
  };
  if (tau < edge_) return half_cosine(tau, 1.0);
  if (tau > duration_ - edge_) return half_cosine(tau - (duration_ - edge_), -1.0);
  return {height_, 0.0};
}

double Obstacle::next_breakpoint(double t) const {
  const std::array<double, 4> breakpoints = {start_, start_ + edge_, start_ + duration_ - edge_,
                                             start_ + duration_};
  for (double time : breakpoints) {
    if (time > t) return time;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace hpsim
