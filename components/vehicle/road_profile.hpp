// Road profiles as functions of time with their exact rates: what vehicle.road outputs.
//   harmonic sum: z = sum_i a_i cos(w_i t + p_i),  z' = -sum_i a_i w_i sin(w_i t + p_i)
//   filtered noise (paper Eq. 60): z' = -a z + g w(t), w unit white-noise samples joined by a
//     Catmull-Rom cubic, solved exactly over each sample interval
//   two-track coherence of a right track with its left (partner) track, isotropic surface
//   (Kamash & Robson 1978) for Gd ~ n^-2:  gamma(n) = 2 pi n B K1(2 pi n B), B the spacing
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace hpsim {

struct RoadPoint {
  double height = 0.0;  // [m]
  double rate = 0.0;    // d height / dt [m/s]
};

// The isotropic-surface coherence of two tracks `spacing` apart at spatial frequency n
// (the cross-spectral density over the spectral density) for Gd(n) ~ n^-2: 1 at n = 0,
// falling to 0.5 at n = 0.200 / spacing.
double isotropic_coherence(double n, double spacing);

// A sum of cosines a_i cos(w_i t + p_i).
class HarmonicSum {
 public:
  void add(double amplitude, double omega, double phase);
  // Adds gamma times the partner track's harmonic, amplitude cos(w t + partner_phase), and
  // sqrt(1 - gamma^2) times its own, amplitude cos(w t + own_phase): over random phases the
  // harmonic's mean power is amplitude^2 / 2 whatever gamma, and gamma its coherence with
  // the partner (the common-plus-independent construction of Liu et al., MSSP 2015).
  void add_coherent(double amplitude, double omega, double own_phase, double partner_phase,
                    double gamma);
  RoadPoint at(double t) const;

 private:
  std::vector<double> amplitude_, omega_, phase_;
};

// c0 + c1 tau + c2 tau^2 + c3 tau^3.
struct Cubic {
  std::array<double, 4> c{};
  double operator()(double tau) const { return c[0] + tau * (c[1] + tau * (c[2] + tau * c[3])); }
  // The same cubic in tau counted from `by`.
  Cubic shifted(double by) const;
  Cubic operator-(const Cubic& other) const;
};

// A chain of one or two first-order lags driven by a cubic w(tau):
//   x1' = -r1 x1 + g1 w,   x2' = -r2 x2 + g2 x1
// solved by its Taylor series, on sub-steps with r h <= 1/2 so that the series converges
// fast and without cancellation whatever the rates.
class LagChain {
 public:
  LagChain() = default;
  LagChain(int stages, std::array<double, 2> rates, std::array<double, 2> gains)
      : stages_(stages), rates_(rates), gains_(gains) {}
  // Each stage's value and rate at tau from `start` at 0.
  std::array<RoadPoint, 2> at(const Cubic& input, std::array<double, 2> start, double tau) const;

 private:
  std::array<RoadPoint, 2> series(const Cubic& input, std::array<double, 2> start,
                                  double tau) const;

  int stages_ = 1;
  std::array<double, 2> rates_{}, gains_{};
};

// The paper's filtered white noise (Eq. 60) under one wheel: z' = -pole z + gain w(t) from
// z(0) = 0, w the unit normal samples of `seed` every `period` (0 at and before t = 0),
// joined by a Catmull-Rom cubic: continuous slope, so the road is C2. The heights at the
// sample times and the samples are kept as they are needed (a model's components serve one
// simulation at a time).
class FilteredNoise {
 public:
  FilteredNoise() = default;
  FilteredNoise(std::uint64_t seed, double pole, double gain, double period)
      : seed_(seed), period_(period), filter_(1, {pole, 0.0}, {gain, 0.0}) {}
  double period() const { return period_; }
  // The noise over sample interval k, in tau from t = k period.
  Cubic noise(std::size_t k) const;
  double height_at_sample(std::size_t k) const;
  RoadPoint at(double t) const;

 private:
  double sample(long long j) const;

  std::uint64_t seed_ = 1;
  double period_ = 1.0;
  LagChain filter_;
  mutable std::vector<double> heights_;  // z at the sample times
  mutable std::vector<double> samples_;  // the unit normals w_1, w_2, ...
};

// A filtered-noise track coherent with a partner track of another seed:
//   z = z_own + y,  y' = -b (y - u),  u = z_partner - z_own,  b = 2 pi n_c V
// u is the filtered noise of w_partner - w_own, so (u, y) is a two-lag chain. The spectrum
// is the filtered noise's (|b/(s+b)|^2 + |s/(s+b)|^2 = 1), and the real part of the
// coherence with the partner is 1 / (1 + (n/n_c)^2). n_c = 1 / (2 pi B) gives the
// left-right difference, the roll input, the variance of the isotropic surface's for
// Gd ~ n^-2 (the integral of (1 - gamma(n)) n^-2 is pi^2 B for both).
class CoherentFilteredNoise {
 public:
  CoherentFilteredNoise() = default;
  CoherentFilteredNoise(FilteredNoise own, FilteredNoise partner, double pole, double gain,
                        double bandwidth)
      : own_(std::move(own)),
        partner_(std::move(partner)),
        chain_(2, {pole, bandwidth}, {gain, bandwidth}) {}
  RoadPoint at(double t) const;

 private:
  RoadPoint coherent_part(std::size_t k, double tau) const;

  FilteredNoise own_, partner_;
  LagChain chain_;
  mutable std::vector<double> coherent_;  // y at the sample times
};

// One obstacle on a flat road, crossed at speed V from time `start` for `duration` =
// length / V: a cosine bump (a pothole when the height is negative),
//   z = h (1 - cos(2 pi s)) / 2,  s = (t - start) / duration,
// or a plank of height h whose two edges rise and fall as half-cosines over
// `edge_duration` = edge / V. The curvature jumps at its breakpoints (time events).
class Obstacle {
 public:
  enum class Shape { kCosineBump, kPlank };
  Obstacle() = default;
  Obstacle(Shape shape, double height, double start, double duration, double edge_duration)
      : shape_(shape), height_(height), start_(start), duration_(duration), edge_(edge_duration) {}
  RoadPoint at(double t) const;
  // The first breakpoint after t (infinity after the last).
  double next_breakpoint(double t) const;

 private:
  Shape shape_ = Shape::kCosineBump;
  double height_ = 0.0, start_ = 0.0, duration_ = 1.0, edge_ = 0.0;
};

}  // namespace hpsim
