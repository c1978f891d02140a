// ARX identification and its state-space realization: exact recovery of known discrete
// systems (a lightly damped 2nd-order one with delays 0 to 2, a quarter-car suspension
// discretized with a zero-order hold, with one and two inputs) from noise-free data; the
// bias and fit with measurement noise; simulation, fit and order selection; and every
// rejected input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "framework/numerics/identify.hpp"

namespace hpsim {
namespace {

constexpr double kSampleTime = 0.01;

// Built on raw mt19937 output, which the standard fixes (unlike std::normal_distribution's),
// so the noisy cases and their measured numbers are the same with every standard library.
class SeededNoise {
 public:
  explicit SeededNoise(std::uint32_t seed) : engine_(seed) {}
  double uniform() { return (static_cast<double>(engine_()) + 0.5) / 4294967296.0; }
  double gaussian() {  // Box-Muller
    const double radius = std::sqrt(-2.0 * std::log(uniform()));
    return radius * std::cos(2.0 * std::numbers::pi * uniform());
  }
  bool coin() { return (engine_() >> 31) != 0; }

 private:
  std::mt19937 engine_;
};

// Random binary +-1, a new level drawn every `hold` samples.
Eigen::VectorXd prbs(Eigen::Index samples, int hold, std::uint32_t seed) {
  SeededNoise noise(seed);
  Eigen::VectorXd u(samples);
  double level = 1.0;
  for (Eigen::Index k = 0; k < samples; ++k) {
    if (k % hold == 0) level = noise.coin() ? 1.0 : -1.0;
    u(k) = level;
  }
  return u;
}

Eigen::VectorXd white_noise(Eigen::Index samples, double sigma, std::uint32_t seed) {
  SeededNoise noise(seed);
  Eigen::VectorXd e(samples);
  for (Eigen::Index k = 0; k < samples; ++k) e(k) = sigma * noise.gaussian();
  return e;
}

// The ARX difference equation run directly from rest, with equation error e if given.
Eigen::VectorXd arx_output(const Eigen::VectorXd& a, const Eigen::MatrixXd& b, int delay,
                           const Eigen::MatrixXd& u, const Eigen::VectorXd* e = nullptr) {
  const Eigen::Index samples = u.rows();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(samples);
  for (Eigen::Index k = 0; k < samples; ++k) {
    double value = e != nullptr ? (*e)(k) : 0.0;
    for (Eigen::Index i = 1; i <= a.size(); ++i) {
      if (k - i >= 0) value -= a(i - 1) * y(k - i);
    }
    for (Eigen::Index j = 0; j < b.cols(); ++j) {
      for (Eigen::Index l = 0; l < b.rows(); ++l) {
        if (k - delay - l >= 0) value += b(l, j) * u(k - delay - l, j);
      }
    }
    y(k) = value;
  }
  return y;
}

// a_1 .. a_n of prod (1 - r q^-1) for real or conjugate-paired roots r.
Eigen::VectorXd monic_from_roots(const std::vector<std::complex<double>>& roots) {
  std::vector<std::complex<double>> coefficients{1.0};
  for (const std::complex<double>& root : roots) {
    coefficients.push_back(0.0);
    for (std::size_t i = coefficients.size() - 1; i > 0; --i) {
      coefficients[i] -= root * coefficients[i - 1];
    }
  }
  Eigen::VectorXd a(roots.size());
  for (std::size_t i = 0; i < roots.size(); ++i) a(i) = coefficients[i + 1].real();
  return a;
}

// A lightly damped mode (Hz, damping ratio) sampled at kSampleTime: the pair exp(s T).
std::vector<std::complex<double>> sampled_mode(double frequency, double damping) {
  const double omega = 2.0 * std::numbers::pi * frequency;
  const std::complex<double> s(-damping * omega, omega * std::sqrt(1.0 - damping * damping));
  return {std::exp(s * kSampleTime), std::exp(std::conj(s) * kSampleTime)};
}

// Rows 0 .. count-1: D, C B, C A B, .. (single output; one column per input).
Eigen::MatrixXd markov_parameters(const DiscreteStateSpace& model, int count) {
  Eigen::MatrixXd markov(count, model.B.cols());
  markov.row(0) = model.D;
  Eigen::MatrixXd power_times_b = model.B;
  for (int k = 1; k < count; ++k) {
    markov.row(k) = model.C * power_times_b;
    power_times_b = model.A * power_times_b;
  }
  return markov;
}

// The impulse response of the ARX difference equation itself, per input.
Eigen::MatrixXd arx_impulse_response(const Eigen::VectorXd& a, const Eigen::MatrixXd& b, int delay,
                                     int count) {
  Eigen::MatrixXd response(count, b.cols());
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    Eigen::MatrixXd impulse = Eigen::MatrixXd::Zero(count, b.cols());
    impulse(0, j) = 1.0;
    response.col(j) = arx_output(a, b, delay, impulse);
  }
  return response;
}

// Largest distance from an expected pole to the nearest unused eigenvalue of A.
double pole_mismatch(const Eigen::MatrixXd& a, const std::vector<std::complex<double>>& poles) {
  if (static_cast<std::size_t>(a.rows()) != poles.size()) return INFINITY;
  const Eigen::VectorXcd eigenvalues = a.eigenvalues();
  std::vector<bool> used(poles.size(), false);
  double worst = 0.0;
  for (const std::complex<double>& pole : poles) {
    std::size_t nearest = 0;
    double distance = INFINITY;
    for (std::size_t i = 0; i < used.size(); ++i) {
      const double d = std::abs(eigenvalues(static_cast<Eigen::Index>(i)) - pole);
      if (!used[i] && d < distance) distance = d, nearest = i;
    }
    used[nearest] = true;
    worst = std::max(worst, distance);
  }
  return worst;
}

double max_abs(const Eigen::MatrixXd& m) { return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff(); }

// The ARX system of `a`, `b`, `delay` identified from its noise-free response to u, checked
// coefficient by coefficient and through the realization's poles and Markov parameters.
void expect_exact_recovery(const Eigen::VectorXd& a, const Eigen::MatrixXd& b, int delay,
                           const Eigen::MatrixXd& u, const Eigen::VectorXd& y,
                           ArxNoise noise = ArxNoise::equation_error) {
  const ArxOrders orders{static_cast<int>(a.size()), static_cast<int>(b.rows()), delay};
  const Identification id = identify_arx(u, y, kSampleTime, orders, noise);
  EXPECT_LT(max_abs(id.a - a), 1e-9) << id.a.transpose();
  EXPECT_LT(max_abs(id.b - b), 1e-9 * max_abs(b)) << id.b.transpose();

  const int states = std::max(orders.na, delay + orders.nb - 1);
  ASSERT_EQ(id.model.A.rows(), states);
  EXPECT_EQ(id.model.sample_time, kSampleTime);
  // The ARX poles, plus one at 0 per state beyond na.
  std::vector<std::complex<double>> poles;
  const Eigen::VectorXcd roots = [&] {
    if (a.size() == 0) return Eigen::VectorXcd();
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(a.size(), a.size());
    companion.row(0) = -a.transpose();
    companion.bottomLeftCorner(a.size() - 1, a.size() - 1).setIdentity();
    return Eigen::VectorXcd(companion.eigenvalues());
  }();
  for (Eigen::Index i = 0; i < roots.size(); ++i) poles.push_back(roots(i));
  for (int i = orders.na; i < states; ++i) poles.push_back(0.0);
  EXPECT_LT(pole_mismatch(id.model.A, poles), 1e-8);

  const int count = 200;
  const Eigen::MatrixXd markov = markov_parameters(id.model, count);
  const Eigen::MatrixXd expected = arx_impulse_response(a, b, delay, count);
  EXPECT_LT(max_abs(markov - expected), 1e-8 * max_abs(expected));
  if (delay > 0) {
    EXPECT_EQ(max_abs(id.model.D), 0.0);
  }
  EXPECT_NEAR(id.fit_percent, 100.0, 1e-6);
  EXPECT_NEAR(id.one_step_fit_percent, 100.0, 1e-6);
}

struct ArxCoefficients {
  Eigen::VectorXd a;
  Eigen::MatrixXd b;  // nb x inputs
};

// Body bounce 1.2 Hz with 20 % damping at 0.01 s; numerator scaled to unit static gain.
ArxCoefficients lightly_damped_second_order() {
  ArxCoefficients system;
  system.a = monic_from_roots(sampled_mode(1.2, 0.2));
  system.b = Eigen::MatrixXd(2, 1);
  system.b << 1.0, 0.8;
  system.b *= (1.0 + system.a.sum()) / system.b.sum();
  return system;
}

TEST(IdentifyArx, RecoversASecondOrderSystemExactlyWithDelaysZeroToTwo) {
  const ArxCoefficients system = lightly_damped_second_order();
  const Eigen::VectorXd u = prbs(2000, 5, 11);
  for (int delay : {0, 1, 2}) {
    SCOPED_TRACE("delay " + std::to_string(delay));
    const Eigen::VectorXd y = arx_output(system.a, system.b, delay, u);
    expect_exact_recovery(system.a, system.b, delay, u, y);
    // Noise-free data are a fixed point of the output-error iterations.
    expect_exact_recovery(system.a, system.b, delay, u, y, ArxNoise::output_error);
  }
  // With delay 0 the first coefficient is a direct feedthrough.
  const Identification id =
      identify_arx(u, arx_output(system.a, system.b, 0, u), kSampleTime, {2, 2, 0});
  EXPECT_NEAR(id.model.D(0, 0), system.b(0, 0), 1e-12);
}

// Quarter car (body 400 kg, wheel 40 kg, spring 20 kN/m, damper 1.5 kN s/m, tyre 200 kN/m):
// body bounce near 1.1 Hz and wheel hop near 11.6 Hz, both about 25 % damped. Inputs the
// road height (m) and an actuator force between body and wheel (kN); output the suspension
// travel. Discretized exactly with a zero-order hold at 0.01 s.
struct QuarterCar {
  DiscreteStateSpace discrete;
  std::vector<std::complex<double>> poles;  // exp(s T) of the continuous eigenvalues
};

QuarterCar quarter_car() {
  const double body = 400.0, wheel = 40.0, spring = 20e3, damper = 1.5e3, tyre = 200e3;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4);  // (z_body, z_wheel, v_body, v_wheel)
  a(0, 2) = a(1, 3) = 1.0;
  a(2, 0) = -spring / body, a(2, 1) = spring / body;
  a(2, 2) = -damper / body, a(2, 3) = damper / body;
  a(3, 0) = spring / wheel, a(3, 1) = -(spring + tyre) / wheel;
  a(3, 2) = damper / wheel, a(3, 3) = -damper / wheel;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(4, 2);
  b(3, 0) = tyre / wheel;
  b(2, 1) = 1e3 / body, b(3, 1) = -1e3 / wheel;

  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(6, 6);
  augmented.topLeftCorner(4, 4) = a * kSampleTime;
  augmented.topRightCorner(4, 2) = b * kSampleTime;
  const Eigen::MatrixXd hold = augmented.exp();
  QuarterCar car;
  car.discrete.A = hold.topLeftCorner(4, 4);
  car.discrete.B = hold.topRightCorner(4, 2);
  car.discrete.C = Eigen::MatrixXd(1, 4);
  car.discrete.C << 1.0, -1.0, 0.0, 0.0;
  car.discrete.D = Eigen::MatrixXd::Zero(1, 2);
  car.discrete.sample_time = kSampleTime;
  const Eigen::VectorXcd continuous = a.eigenvalues();
  for (Eigen::Index i = 0; i < 4; ++i) car.poles.push_back(std::exp(continuous(i) * kSampleTime));
  return car;
}

// The car's ARX coefficients from its poles and Markov parameters h: A(q) G(q) = B(q) gives
// beta_k = h_k + sum_i alpha_i h_(k-i); with D = 0, b_l = beta_(l+1).
ArxCoefficients quarter_car_arx(const QuarterCar& car, Eigen::Index input) {
  ArxCoefficients arx;
  arx.a = monic_from_roots(car.poles);
  const Eigen::MatrixXd h = markov_parameters(car.discrete, 8);
  arx.b = Eigen::MatrixXd(4, 1);
  for (int l = 0; l < 4; ++l) {
    const int k = l + 1;
    double beta = h(k, input);
    for (int i = 1; i <= 4 && i <= k; ++i) beta += arx.a(i - 1) * h(k - i, input);
    arx.b(l, 0) = beta;
  }
  return arx;
}

// x(k+1) = A x + B u, y = C x + D u written out, independent of simulate_discrete.
Eigen::VectorXd run_by_hand(const DiscreteStateSpace& model, const Eigen::MatrixXd& u,
                            Eigen::VectorXd x) {
  Eigen::VectorXd y(u.rows());
  for (Eigen::Index k = 0; k < u.rows(); ++k) {
    double output = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) output += model.C(0, i) * x(i);
    for (Eigen::Index j = 0; j < u.cols(); ++j) output += model.D(0, j) * u(k, j);
    y(k) = output;
    Eigen::VectorXd next = Eigen::VectorXd::Zero(x.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      for (Eigen::Index m = 0; m < x.size(); ++m) next(i) += model.A(i, m) * x(m);
      for (Eigen::Index j = 0; j < u.cols(); ++j) next(i) += model.B(i, j) * u(k, j);
    }
    x = next;
  }
  return y;
}

DiscreteStateSpace road_input_only(const QuarterCar& car) {
  DiscreteStateSpace road = car.discrete;
  road.B = car.discrete.B.col(0);
  road.D = car.discrete.D.col(0);
  return road;
}

TEST(IdentifyArx, RecoversAQuarterCarSuspensionExactlyWithDelaysOneAndTwo) {
  const QuarterCar car = quarter_car();
  const ArxCoefficients truth = quarter_car_arx(car, 0);
  // The data satisfy the fourth-order difference equation (Cayley-Hamilton): beta_5 = 0.
  const DiscreteStateSpace road = road_input_only(car);
  const Eigen::VectorXd road_height = 0.01 * prbs(3000, 3, 7);
  const Eigen::VectorXd travel = run_by_hand(road, road_height, Eigen::VectorXd::Zero(4));
  expect_exact_recovery(truth.a, truth.b, 1, road_height, travel);
  expect_exact_recovery(truth.a, truth.b, 1, road_height, travel, ArxNoise::output_error);

  // One more sample of transport delay: the same coefficients and an extra pole at 0.
  Eigen::VectorXd delayed_height = Eigen::VectorXd::Zero(road_height.size());
  delayed_height.tail(road_height.size() - 1) = road_height.head(road_height.size() - 1);
  const Eigen::VectorXd delayed_travel =
      run_by_hand(road, delayed_height, Eigen::VectorXd::Zero(4));
  expect_exact_recovery(truth.a, truth.b, 2, road_height, delayed_travel);

  // And the realization's poles are the physical ones.
  const Identification id = identify_arx(road_height, travel, kSampleTime, {4, 4, 1});
  EXPECT_LT(pole_mismatch(id.model.A, car.poles), 1e-8);
  EXPECT_LT(max_abs(markov_parameters(id.model, 300) - markov_parameters(road, 300)),
            1e-8 * max_abs(markov_parameters(road, 300)));
}

TEST(IdentifyArx, RecoversBothInputsOfTheActiveSuspension) {
  const QuarterCar car = quarter_car();
  Eigen::MatrixXd u(3000, 2);
  u.col(0) = 0.01 * prbs(3000, 3, 21);
  u.col(1) = 0.5 * prbs(3000, 4, 22);
  const Eigen::VectorXd y = run_by_hand(car.discrete, u, Eigen::VectorXd::Zero(4));
  const Identification id = identify_arx(u, y, kSampleTime, {4, 4, 1});
  for (Eigen::Index input = 0; input < 2; ++input) {
    const ArxCoefficients truth = quarter_car_arx(car, input);
    EXPECT_LT(max_abs(id.a - truth.a), 1e-9);
    EXPECT_LT(max_abs(id.b.col(input) - truth.b), 1e-9 * max_abs(truth.b)) << input;
  }
  ASSERT_EQ(id.model.B.cols(), 2);
  EXPECT_LT(pole_mismatch(id.model.A, car.poles), 1e-8);
  const Eigen::MatrixXd expected = markov_parameters(car.discrete, 300);
  EXPECT_LT(max_abs(markov_parameters(id.model, 300) - expected), 1e-8 * max_abs(expected));
  EXPECT_NEAR(id.fit_percent, 100.0, 1e-6);
}

TEST(IdentifyArx, FitsDataThatDoNotStartAtRestThroughTheEstimatedInitialState) {
  const QuarterCar car = quarter_car();
  const DiscreteStateSpace road = road_input_only(car);
  const Eigen::VectorXd u = 0.01 * prbs(2000, 3, 5);
  const Eigen::VectorXd x0 = (Eigen::VectorXd(4) << 0.02, -0.01, 0.1, 0.3).finished();
  const Eigen::VectorXd y = run_by_hand(road, u, x0);
  const Identification id = identify_arx(u, y, kSampleTime, {4, 4, 1});
  EXPECT_NEAR(id.fit_percent, 100.0, 1e-6);
  // From rest the transient would count against the model.
  const Eigen::VectorXd from_rest = simulate_discrete(id.model, u);
  EXPECT_LT(fit_percent(y, from_rest), 99.0);
  EXPECT_NEAR(fit_percent(y, simulate_discrete(id.model, u, &id.initial_state)), 100.0, 1e-6);
}

// Measurement noise on the suspension travel, 2 % of its RMS. Plain ARX treats it as equation
// error A(q) v, which at 0.01 s is mostly high-frequency noise the system cannot produce, so
// its coefficients are far off; the output-error iterations fit to the noise floor.
TEST(IdentifyArx, MeasurementNoiseLowersTheFitToTheNoiseFloorWithOutputError) {
  const QuarterCar car = quarter_car();
  const DiscreteStateSpace road = road_input_only(car);
  const ArxCoefficients truth = quarter_car_arx(car, 0);
  const Eigen::VectorXd u = 0.01 * prbs(5000, 3, 31);
  const Eigen::VectorXd clean = run_by_hand(road, u, Eigen::VectorXd::Zero(4));
  const double rms = std::sqrt(clean.squaredNorm() / clean.size());
  const Eigen::VectorXd noisy = clean + white_noise(clean.size(), 0.02 * rms, 32);
  // What the true system itself scores against the noisy data (measured 98.01 %).
  const double noise_floor = fit_percent(noisy, clean);

  const Identification oe = identify_arx(u, noisy, kSampleTime, {4, 4, 1}, ArxNoise::output_error);
  const double oe_clean = fit_percent(clean, simulate_discrete(oe.model, u, &oe.initial_state));
  // Measured: fit 98.012 %, against the clean output 99.915 %, |a - a_true| 9.6e-4,
  // |b - b_true| 6.6e-4 of max |b|, poles within 1.6e-4.
  EXPECT_LT(oe.fit_percent, 100.0);
  EXPECT_GT(oe.fit_percent, noise_floor - 0.01);
  EXPECT_GT(oe_clean, 99.8);
  EXPECT_LT(max_abs(oe.a - truth.a), 3e-3);
  EXPECT_LT(max_abs(oe.b - truth.b), 2e-3 * max_abs(truth.b));
  EXPECT_LT(pole_mismatch(oe.model.A, car.poles), 5e-4);
  EXPECT_EQ(max_abs(oe.K), 0.0);
  EXPECT_TRUE(oe.converged);

  // Measured: fit 71.5 %, |a - a_true| 3.9, poles off by 1.7 (0.5 % noise already gives 66 %).
  const Identification arx = identify_arx(u, noisy, kSampleTime, {4, 4, 1});
  EXPECT_LT(arx.fit_percent, 80.0);
  EXPECT_GT(max_abs(arx.a - truth.a), 1.0);
}

// Noise that is ARX's own equation error: least squares is consistent, so the coefficients
// approach the truth, and the innovations form with K = -alpha predicts one step ahead
// exactly as the ARX equation does.
TEST(IdentifyArx, EquationErrorNoiseGivesCloseCoefficientsAndTheInnovationsPredictor) {
  const ArxCoefficients system = lightly_damped_second_order();
  const Eigen::VectorXd u = prbs(20000, 5, 41);
  const Eigen::VectorXd e = white_noise(u.size(), 1e-3, 42);
  const Eigen::VectorXd clean = arx_output(system.a, system.b, 1, u);
  const Eigen::VectorXd y = arx_output(system.a, system.b, 1, u, &e);
  const Identification id = identify_arx(u, y, kSampleTime, {2, 2, 1});
  // Measured: fit 91.70 % (the noise passes through 1 / A(q), resonant), one-step 99.854 %,
  // against the clean output 99.77 %, |a - a_true| 3.9e-5, |b - b_true| 7.9e-4 of max |b|.
  EXPECT_LT(id.fit_percent, 100.0);
  EXPECT_GT(id.fit_percent, 90.0);
  EXPECT_GT(id.one_step_fit_percent, 99.8);
  EXPECT_GT(fit_percent(clean, simulate_discrete(id.model, u)), 99.5);
  EXPECT_LT(max_abs(id.a - system.a), 2e-4);
  EXPECT_LT(max_abs(id.b - system.b), 3e-3 * max_abs(system.b));

  // x^(k+1) = A x^ + B u + K (y - C x^ - D u) against -a_1 y(k-1) - a_2 y(k-2) + b_0 u(k-1)
  // + b_1 u(k-2) with the identified coefficients, once the 2-sample history is in.
  const DiscreteStateSpace& m = id.model;
  Eigen::VectorXd state = Eigen::VectorXd::Zero(m.A.rows());
  ASSERT_EQ(state.size(), 2);
  double worst = 0.0;
  Eigen::VectorXd arx_prediction(y.size() - 2);
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    const double predicted = (m.C * state + m.D * u(k))(0);
    state = m.A * state + m.B * u(k) + id.K * (y(k) - predicted);
    if (k < 2) continue;
    arx_prediction(k - 2) =
        -id.a(0) * y(k - 1) - id.a(1) * y(k - 2) + id.b(0, 0) * u(k - 1) + id.b(1, 0) * u(k - 2);
    worst = std::max(worst, std::abs(predicted - arx_prediction(k - 2)));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(fit_percent(y.tail(y.size() - 2), arx_prediction), id.one_step_fit_percent, 1e-9);
}

// An unstable A(q) cannot filter, so the output-error iterations stop at the ARX estimate
// and say so; for noise-free data that estimate is exact all the same.
TEST(IdentifyArx, OutputErrorReportsAnUnstableStartAndKeepsTheArxEstimate) {
  const Eigen::VectorXd a = (Eigen::VectorXd(2) << -2.02, 1.0201).finished();  // poles 1.01, 1.01
  const Eigen::MatrixXd b = (Eigen::MatrixXd(1, 1) << 0.5).finished();
  const Eigen::VectorXd u = prbs(300, 2, 81);
  const Eigen::VectorXd y = arx_output(a, b, 1, u);
  const Identification id = identify_arx(u, y, kSampleTime, {2, 1, 1}, ArxNoise::output_error);
  EXPECT_FALSE(id.converged);
  EXPECT_LT(max_abs(id.a - a), 1e-9);
  EXPECT_LT(max_abs(id.b - b), 1e-9);
  EXPECT_TRUE(identify_arx(u, y, kSampleTime, {2, 1, 1}).converged);
}

// No output lags: a finite impulse response, realized as a delay line; with neither lags nor
// delay, a static gain with no states.
TEST(IdentifyArx, RealizesFiniteImpulseResponsesAndStaticGains) {
  const Eigen::VectorXd u = prbs(200, 1, 91);
  const Eigen::MatrixXd b = (Eigen::MatrixXd(3, 1) << 0.5, -0.25, 0.125).finished();
  const Eigen::VectorXd a(0);
  expect_exact_recovery(a, b, 2, u, arx_output(a, b, 2, u));
  const Identification fir = identify_arx(u, arx_output(a, b, 2, u), kSampleTime, {0, 3, 2});
  ASSERT_EQ(fir.model.A.rows(), 4);
  Eigen::MatrixXd shift = Eigen::MatrixXd::Zero(4, 4);
  shift.topRightCorner(3, 3).setIdentity();
  EXPECT_EQ(fir.model.A, shift);

  const Identification gain = identify_arx(u, 3.0 * u, kSampleTime, {0, 1, 0});
  EXPECT_EQ(gain.model.A.rows(), 0);
  EXPECT_NEAR(gain.model.D(0, 0), 3.0, 1e-14);
  EXPECT_NEAR(gain.fit_percent, 100.0, 1e-9);
}

TEST(SimulateDiscrete, MatchesAHandRolledLoop) {
  DiscreteStateSpace model;
  model.A = (Eigen::MatrixXd(2, 2) << 0.9, 0.2, -0.3, 0.7).finished();
  model.B = (Eigen::MatrixXd(2, 2) << 1.0, 0.5, 0.0, -1.0).finished();
  model.C = (Eigen::MatrixXd(2, 2) << 1.0, 0.0, 0.4, -2.0).finished();
  model.D = (Eigen::MatrixXd(2, 2) << 0.0, 0.1, 0.3, 0.0).finished();
  model.sample_time = 0.5;
  Eigen::MatrixXd u(50, 2);
  u.col(0) = prbs(50, 1, 3);
  u.col(1) = white_noise(50, 1.0, 4);
  const Eigen::VectorXd x0 = (Eigen::VectorXd(2) << 1.0, -2.0).finished();

  Eigen::MatrixXd expected(50, 2);
  double x1 = x0(0), x2 = x0(1);
  for (Eigen::Index k = 0; k < 50; ++k) {
    const double u1 = u(k, 0), u2 = u(k, 1);
    expected(k, 0) = x1 + 0.1 * u2;
    expected(k, 1) = 0.4 * x1 - 2.0 * x2 + 0.3 * u1;
    const double next1 = 0.9 * x1 + 0.2 * x2 + u1 + 0.5 * u2;
    const double next2 = -0.3 * x1 + 0.7 * x2 - u2;
    x1 = next1, x2 = next2;
  }
  EXPECT_LT(max_abs(simulate_discrete(model, u, &x0) - expected), 1e-12);

  // From rest by default: the first output is D u(0) alone.
  const Eigen::MatrixXd from_rest = simulate_discrete(model, u);
  EXPECT_NEAR(from_rest(0, 0), 0.1 * u(0, 1), 1e-15);
  EXPECT_NEAR(from_rest(0, 1), 0.3 * u(0, 0), 1e-15);
}

TEST(FitPercent, KnownValues) {
  const Eigen::VectorXd measured = (Eigen::VectorXd(4) << 1.0, 2.0, 3.0, 4.0).finished();
  EXPECT_DOUBLE_EQ(fit_percent(measured, measured), 100.0);
  EXPECT_NEAR(fit_percent(measured, Eigen::VectorXd::Constant(4, 2.5)), 0.0, 1e-12);
  // ||error|| = 1 against ||y - mean|| = sqrt(5).
  const Eigen::VectorXd one_off = (Eigen::VectorXd(4) << 2.0, 2.0, 3.0, 4.0).finished();
  EXPECT_NEAR(fit_percent(measured, one_off), 100.0 * (1.0 - 1.0 / std::sqrt(5.0)), 1e-12);
  // The mirror image about the mean is twice as far as the mean: -100.
  EXPECT_NEAR(fit_percent(measured, Eigen::VectorXd::Constant(4, 5.0) - measured), -100.0, 1e-12);
}

TEST(SelectArxOrders, FindsTheQuarterCarsFourthOrder) {
  const QuarterCar car = quarter_car();
  const DiscreteStateSpace road = road_input_only(car);
  const Eigen::VectorXd u = 0.01 * prbs(3000, 3, 51);
  const Eigen::VectorXd y = run_by_hand(road, u, Eigen::VectorXd::Zero(4));
  const ArxOrderSelection selection = select_arx_orders(u, y, kSampleTime, {.max_order = 6});
  EXPECT_EQ(selection.orders.na, 4);
  EXPECT_EQ(selection.orders.nb, 4);
  EXPECT_EQ(selection.orders.delay, 1);
  ASSERT_EQ(selection.validation_fit_percent.size(), 6u);
  for (int i = 0; i < 3; ++i) EXPECT_LT(selection.validation_fit_percent[i], 99.0) << i;
  EXPECT_NEAR(selection.validation_fit_percent[3], 100.0, 1e-6);
  // Noise-free data cannot support more parameters than the system has.
  EXPECT_TRUE(std::isnan(selection.validation_fit_percent[4]));
  EXPECT_TRUE(std::isnan(selection.validation_fit_percent[5]));
  EXPECT_NEAR(selection.identification.fit_percent, 100.0, 1e-6);

  // With 2 % measurement noise the fourth order is still the smallest that fits: measured
  // validation fits 0.08, 41.2, 71.8, 98.021, 98.023, 98.026 % for orders 1 to 6.
  const double rms = std::sqrt(y.squaredNorm() / y.size());
  const Eigen::VectorXd noisy = y + white_noise(y.size(), 0.02 * rms, 52);
  const ArxOrderSelection noisy_selection =
      select_arx_orders(u, noisy, kSampleTime, {.max_order = 6, .noise = ArxNoise::output_error});
  EXPECT_EQ(noisy_selection.orders.na, 4);
  EXPECT_GT(noisy_selection.validation_fit_percent[3], 97.5);
}

void expect_rejected(const std::function<void()>& call, const std::string& expected_text) {
  try {
    call();
    ADD_FAILURE() << "no exception; expected one saying \"" << expected_text << "\"";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(expected_text), std::string::npos) << error.what();
  }
}

TEST(IdentifyArx, RejectsInvalidInputsSayingWhatIsWrong) {
  const ArxCoefficients system = lightly_damped_second_order();
  const Eigen::VectorXd u = prbs(400, 5, 61);
  const Eigen::VectorXd y = arx_output(system.a, system.b, 1, u);
  const ArxOrders orders{2, 2, 1};

  expect_rejected([&] { identify_arx(u.head(399), y, kSampleTime, orders); },
                  "u has 399 samples (rows) but y has 400");
  expect_rejected([&] { identify_arx(Eigen::MatrixXd(400, 0), y, kSampleTime, orders); },
                  "u has no columns");
  expect_rejected([&] { identify_arx(u.head(5), y.head(5), kSampleTime, orders); },
                  "5 samples are too few for na = 2, nb = 2, delay = 1");
  Eigen::VectorXd with_nan = u;
  with_nan(17) = NAN;
  expect_rejected([&] { identify_arx(with_nan, y, kSampleTime, orders); },
                  "u(17) is nan; expected finite values");
  Eigen::VectorXd with_inf = y;
  with_inf(3) = INFINITY;
  expect_rejected([&] { identify_arx(u, with_inf, kSampleTime, orders); }, "y(3) is inf");
  expect_rejected([&] { identify_arx(u, y, kSampleTime, {-1, 2, 1}); }, "na is -1");
  expect_rejected([&] { identify_arx(u, y, kSampleTime, {2, 0, 1}); }, "nb is 0");
  expect_rejected([&] { identify_arx(u, y, kSampleTime, {2, 2, -1}); }, "delay is -1");
  expect_rejected([&] { identify_arx(u, y, 0.0, orders); }, "sample_time is 0");
  expect_rejected([&] { identify_arx(u, y, -0.01, orders); }, "sample_time is -0.01");
  expect_rejected([&] { identify_arx(u, y, NAN, orders); }, "sample_time is nan");
  expect_rejected(
      [&] { identify_arx(u, Eigen::VectorXd::Constant(400, 2.0), kSampleTime, orders); },
      "y is constant");
  // A constant input cannot separate b_0 from b_1.
  const Eigen::VectorXd step = Eigen::VectorXd::Ones(400);
  expect_rejected(
      [&] { identify_arx(step, arx_output(system.a, system.b, 1, step), kSampleTime, orders); },
      "rank deficient (numerical rank");
  // Nor can noise-free second-order data pin down a third-order model.
  expect_rejected([&] { identify_arx(u, y, kSampleTime, {3, 3, 1}); }, "rank deficient");
  // Two identical inputs cannot be told apart.
  Eigen::MatrixXd twice(400, 2);
  twice << u, u;
  expect_rejected([&] { identify_arx(twice, y, kSampleTime, orders); }, "rank deficient");
}

TEST(SimulateDiscrete, RejectsInconsistentModelsAndInputs) {
  DiscreteStateSpace model;
  model.A = Eigen::MatrixXd::Identity(2, 2) * 0.5;
  model.B = Eigen::MatrixXd::Ones(2, 1);
  model.C = Eigen::MatrixXd::Ones(1, 2);
  model.D = Eigen::MatrixXd::Zero(1, 1);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Ones(10, 1);
  expect_rejected([&] { simulate_discrete(model, Eigen::MatrixXd::Ones(10, 2)); },
                  "u has 2 columns but the model has 1 inputs");
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  expect_rejected([&] { simulate_discrete(model, u, &x0); },
                  "x0 has 3 entries but the model has 2 states");
  DiscreteStateSpace bad = model;
  bad.A = Eigen::MatrixXd::Zero(2, 3);
  expect_rejected([&] { simulate_discrete(bad, u); }, "A is 2 x 3; expected a square");
  bad = model;
  bad.B = Eigen::MatrixXd::Ones(3, 1);
  expect_rejected([&] { simulate_discrete(bad, u); }, "B has 3 rows but A is 2 x 2");
  bad = model;
  bad.C = Eigen::MatrixXd::Ones(1, 3);
  expect_rejected([&] { simulate_discrete(bad, u); }, "C has 3 columns but A is 2 x 2");
  bad = model;
  bad.D = Eigen::MatrixXd::Zero(2, 1);
  expect_rejected([&] { simulate_discrete(bad, u); },
                  "D is 2 x 1; expected outputs x inputs = 1 x 1");
  bad = model;
  bad.A(1, 0) = NAN;
  expect_rejected([&] { simulate_discrete(bad, u); }, "A(1, 0) is nan");
  Eigen::MatrixXd u_nan = u;
  u_nan(4, 0) = NAN;
  expect_rejected([&] { simulate_discrete(model, u_nan); }, "u(4) is nan");

  DiscreteStateSpace two_outputs = model;
  two_outputs.C = Eigen::MatrixXd::Ones(2, 2);
  two_outputs.D = Eigen::MatrixXd::Zero(2, 1);
  expect_rejected([&] { estimate_initial_state(two_outputs, u, Eigen::VectorXd::Ones(10)); },
                  "the model has 2 outputs; expected one");
}

TEST(FitPercent, RejectsSignalsItCannotCompare) {
  const Eigen::VectorXd measured = (Eigen::VectorXd(3) << 1.0, 2.0, 4.0).finished();
  expect_rejected([&] { fit_percent(measured, measured.head(2)); },
                  "measured has 3 samples but modelled has 2");
  expect_rejected([&] { fit_percent(Eigen::VectorXd(), Eigen::VectorXd()); }, "empty");
  expect_rejected([&] { fit_percent(Eigen::VectorXd::Ones(3), measured); },
                  "measured is constant (1)");
  Eigen::VectorXd with_nan = measured;
  with_nan(1) = NAN;
  expect_rejected([&] { fit_percent(measured, with_nan); }, "modelled(1) is nan");
}

TEST(SelectArxOrders, RejectsInvalidSearches) {
  const Eigen::VectorXd u = prbs(300, 5, 71);
  const Eigen::VectorXd y =
      arx_output(lightly_damped_second_order().a, lightly_damped_second_order().b, 1, u);
  expect_rejected([&] { select_arx_orders(u, y, kSampleTime, {.max_order = 0}); },
                  "max_order is 0");
  expect_rejected([&] { select_arx_orders(u, y, kSampleTime, {.estimation_fraction = 1.0}); },
                  "estimation_fraction is 1");
  expect_rejected([&] { select_arx_orders(u, y, kSampleTime, {.delay = -2}); }, "delay is -2");
  expect_rejected([&] { select_arx_orders(u, y, 0.0); }, "sample_time is 0");
}

}  // namespace
}  // namespace hpsim
