// Identification of a discrete-time linear model from sampled input/output data: an ARX
// model fitted by least squares and realized in state space, as the prediction model of a
// model-predictive controller.
//
// Model. One output y, m inputs u_1 .. u_m, sample time T, orders na >= 0, nb >= 1 and an
// input delay d >= 0 (in samples):
//
//   y(k) + a_1 y(k-1) + ... + a_na y(k-na)
//     = sum_j [ b_0j u_j(k-d) + b_1j u_j(k-d-1) + ... + b_(nb-1)j u_j(k-d-nb+1) ] + e(k)
//
// with e white. In innovations form this is
//
//   x(k+1) = A x(k) + B u(k) + K e(k),    y(k) = C x(k) + D u(k) + e(k).
//
// Regression. For k = n .. N-1, n = max(na, d + nb - 1) (the samples with a full history),
//
//   y(k) = phi(k)^T theta + e(k),
//   phi(k) = [-y(k-1) .. -y(k-na), u_1(k-d) .. u_1(k-d-nb+1), .., u_m(k-d) .. ],
//   theta  = [a_1 .. a_na, b_01 .. b_(nb-1)1, .., b_0m .. ],
//
// and theta minimizes sum e(k)^2. It is solved by column-pivoted Householder QR of the
// regressor with its columns scaled to unit norm: the normal equations would square the
// condition number, which is large for lightly damped systems sampled fast, and the scaling
// makes the rank test independent of the units of u and y. A numerical rank below the number
// of parameters (an input that does not excite enough, e.g. a constant, or orders higher
// than noise-free data need) is an error rather than an arbitrary solution.
//
// Measurement noise. Least squares on the ARX equation is right when the noise is the
// equation error e above, but measurement noise v on y enters it as A(q) v, which a system
// sampled fast turns into mostly high-frequency error its model then chases: the estimate is
// biased, badly so for lightly damped systems (2 % noise took a quarter car's fit from the
// attainable 98 % to 71.5 %). ArxNoise::output_error instead fits y = (B(q) / A(q)) u + v by
// Steiglitz-McBride iterations: least squares again on u and y filtered by 1 / A(q) of the previous
// estimate, whose equation error is then the output error; it is consistent for white v, and K = 0.
//
// Realization. With alpha_i = a_i (0 for i > na) and the numerator beta_i on q^-i
// (beta_(d+l) = b_l, 0 elsewhere), the transfer function
// (beta_0 + .. + beta_n q^-n) / (1 + alpha_1 q^-1 + .. + alpha_n q^-n) is realized with n
// states in observable canonical form:
//
//   A = [-alpha_1 1 0 .. 0; -alpha_2 0 1 .. 0; .. ; -alpha_n 0 .. 0],   C = [1 0 .. 0],
//   B_i = beta_i - alpha_i beta_0,   D = beta_0 (nonzero only when d = 0),   K_i = -alpha_i.
//
// Its eigenvalues are the roots of z^n + alpha_1 z^(n-1) + .. + alpha_n (the ARX poles, plus
// poles at 0 when d + nb - 1 > na), and its Markov parameters D, C A^k B are the ARX impulse
// response. With that K, A - K C is a shift: the Kalman predictor of the innovations form
// is exactly the ARX one-step predictor.
//
// Fit (normalized RMS, as MATLAB's compare): 100 (1 - ||y - y_model|| / ||y - mean(y)||);
// 100 is perfect, 0 no better than the mean, negative worse. The simulation fit runs the
// model on u alone, from the initial state that best matches y (least squares, as compare
// does by default), so that data not starting at rest are not penalized for the transient;
// the one-step fit compares y(k), k = n .. N-1, with the innovations-form predictor
// x(k+1) = A x + B u + K (y - C x - D u) from x = 0, which is phi(k)^T theta for ARX.
//
// Data are deviations from an operating point: no offset is estimated.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace hpsim {

// x(k+1) = A x(k) + B u(k), y(k) = C x(k) + D u(k), sampled every sample_time seconds.
struct DiscreteStateSpace {
  Eigen::MatrixXd A, B, C, D;
  double sample_time = 0.0;
};

// y(k) + a_1 y(k-1) + .. + a_na y(k-na) = b_0 u(k-delay) + .. + b_(nb-1) u(k-delay-nb+1).
struct ArxOrders {
  int na = 0;
  int nb = 1;
  int delay = 0;
};

struct Identification {
  DiscreteStateSpace model;       // n = max(na, delay + nb - 1) states, observable canonical form
  Eigen::MatrixXd K;              // n x 1 innovations gain: -alpha (ARX), 0 (output error)
  Eigen::VectorXd a;              // a_1 .. a_na
  Eigen::MatrixXd b;              // nb x inputs: b(l, j) multiplies u_j(k - delay - l)
  Eigen::VectorXd initial_state;  // the x(0) the simulation fit starts from
  double fit_percent = 0.0;       // simulation on u alone, all samples
  double one_step_fit_percent = 0.0;  // one-step-ahead prediction, samples n .. N-1
  // False only for ArxNoise::output_error when the iterations stopped at an A(q) that is
  // unstable (it cannot filter) or did not settle in 100: the model is then the last stable
  // iterate, the plain ARX estimate if that was already unstable.
  bool converged = true;
};

// How the noise enters, which decides what least squares should minimize.
enum class ArxNoise {
  // A(q) y = B(q) u + e: one least-squares solve. Right for equation error and for
  // noise-free data; biased by measurement noise.
  equation_error,
  // y = (B(q) / A(q)) u + e, e white measurement noise: Steiglitz-McBride iterations from
  // the ARX estimate until theta settles (at most 100; an unstable A(q), which cannot
  // filter, ends them). K = 0, and the one-step prediction is the simulation.
  output_error,
};

// Least-squares ARX fit and its realization. u is N x m (one column per input; a vector for
// one input), y has N samples, both sampled every sample_time. Throws std::invalid_argument
// for inconsistent or non-finite data, invalid orders, too few samples or a rank-deficient
// regression.
Identification identify_arx(const Eigen::MatrixXd& u, const Eigen::VectorXd& y, double sample_time,
                            ArxOrders orders, ArxNoise noise = ArxNoise::equation_error);

// The output (N x outputs) of `model` driven by u (N x inputs) from x0, or from rest.
Eigen::MatrixXd simulate_discrete(const DiscreteStateSpace& model, const Eigen::MatrixXd& u,
                                  const Eigen::VectorXd* x0 = nullptr);

// 100 (1 - ||measured - modelled|| / ||measured - mean(measured)||).
double fit_percent(const Eigen::VectorXd& measured, const Eigen::VectorXd& modelled);

// The x(0) minimizing ||y - y_model|| for the single-output `model` driven by u.
Eigen::VectorXd estimate_initial_state(const DiscreteStateSpace& model, const Eigen::MatrixXd& u,
                                       const Eigen::VectorXd& y);

// The simulation fit of `model` on (u, y) from the estimated initial state, e.g. on
// validation data the model was not fitted to.
double simulation_fit_percent(const DiscreteStateSpace& model, const Eigen::MatrixXd& u,
                              const Eigen::VectorXd& y);

// Order selection: na = nb = 1 .. max_order at a fixed delay, each fitted on the first
// estimation_fraction of the samples and scored by its simulation fit on the rest. The
// smallest order within tolerance_percent of the best score wins, so that extra parameters
// must earn their place.
struct ArxOrderSearch {
  int max_order = 8;
  int delay = 1;
  double estimation_fraction = 2.0 / 3.0;
  double tolerance_percent = 0.1;
  ArxNoise noise = ArxNoise::equation_error;
};

struct ArxOrderSelection {
  ArxOrders orders;
  Identification identification;  // with `orders`, fitted on the estimation samples
  // Index i: na = nb = i + 1. NaN where the regression was rank deficient (the data do not
  // support that many parameters) or had fewer estimation samples than it needs.
  std::vector<double> validation_fit_percent;
};

ArxOrderSelection select_arx_orders(const Eigen::MatrixXd& u, const Eigen::VectorXd& y,
                                    double sample_time, const ArxOrderSearch& search = {});

}  // namespace hpsim
