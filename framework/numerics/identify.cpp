#include "framework/numerics/identify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hpsim {

namespace {

// Relative to the largest pivot of the column-scaled regressor. Lightly damped systems
// sampled fast give legitimately small pivots (4e-3 for the tests' quarter car at 0.01 s,
// 3e-6 at 0.001 s), while dependent columns leave them at rounding level (1e-16 .. 1e-15).
constexpr double kRankTolerance = 1e-10;

std::string text(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::string text(Eigen::Index value) { return std::to_string(value); }

[[noreturn]] void reject(const std::string& caller, const std::string& message) {
  throw std::invalid_argument(caller + ": " + message);
}

void check_finite(const std::string& caller, const std::string& name, const Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) {
        // Vectors by their single index, matrices by (row, column).
        std::ostringstream where;
        where << name << '(';
        if (m.cols() == 1) {
          where << i;
        } else if (m.rows() == 1) {
          where << j;
        } else {
          where << i << ", " << j;
        }
        where << ") is " << m(i, j) << "; expected finite values";
        reject(caller, where.str());
      }
    }
  }
}

void check_sample_time(const std::string& caller, double sample_time) {
  if (!(sample_time > 0.0) || !std::isfinite(sample_time)) {
    reject(caller,
           "sample_time is " + text(sample_time) + "; expected a positive, finite time in seconds");
  }
}

// u (N x m) against y (N): the shapes and values every identification needs.
void check_data(const std::string& caller, const Eigen::MatrixXd& u, const Eigen::VectorXd& y) {
  if (u.cols() < 1) reject(caller, "u has no columns; expected one column per input");
  if (u.rows() != y.size()) {
    reject(caller, "u has " + text(u.rows()) + " samples (rows) but y has " + text(y.size()) +
                       "; expected one row of u per sample of y");
  }
  check_finite(caller, "u", u);
  check_finite(caller, "y", y);
}

void check_orders(const std::string& caller, ArxOrders orders) {
  if (orders.na < 0) {
    reject(caller, "na is " + std::to_string(orders.na) + "; expected na >= 0 output lags");
  }
  if (orders.nb < 1) {
    reject(caller, "nb is " + std::to_string(orders.nb) +
                       "; expected nb >= 1 input coefficients (without input there is no "
                       "model to drive)");
  }
  if (orders.delay < 0) {
    reject(caller, "delay is " + std::to_string(orders.delay) +
                       "; expected a delay >= 0 samples (a negative delay is not causal)");
  }
}

void check_model(const std::string& caller, const DiscreteStateSpace& model) {
  const Eigen::Index n = model.A.rows();
  if (model.A.cols() != n) {
    reject(caller,
           "A is " + text(n) + " x " + text(model.A.cols()) + "; expected a square state matrix");
  }
  if (model.B.rows() != n) {
    reject(caller, "B has " + text(model.B.rows()) + " rows but A is " + text(n) + " x " + text(n) +
                       "; expected one row of B per state");
  }
  if (model.C.cols() != n) {
    reject(caller, "C has " + text(model.C.cols()) + " columns but A is " + text(n) + " x " +
                       text(n) + "; expected one column of C per state");
  }
  if (model.D.rows() != model.C.rows() || model.D.cols() != model.B.cols()) {
    reject(caller, "D is " + text(model.D.rows()) + " x " + text(model.D.cols()) +
                       "; expected outputs x inputs = " + text(model.C.rows()) + " x " +
                       text(model.B.cols()) + " (rows of C x columns of B)");
  }
  check_finite(caller, "A", model.A);
  check_finite(caller, "B", model.B);
  check_finite(caller, "C", model.C);
  check_finite(caller, "D", model.D);
}

// The first sample with a full history, which is also the number of states.
int history_length(ArxOrders orders) { return std::max(orders.na, orders.delay + orders.nb - 1); }

Eigen::Index parameter_count(ArxOrders orders, Eigen::Index inputs) {
  return orders.na + orders.nb * inputs;
}

// Rows k = n .. N-1 of phi(k)^T = [-y(k-1) .. -y(k-na), u_j(k-d) .. u_j(k-d-nb+1) ..].
Eigen::MatrixXd arx_regressor(const Eigen::MatrixXd& u, const Eigen::VectorXd& y,
                              ArxOrders orders) {
  const Eigen::Index start = history_length(orders);
  const Eigen::Index rows = y.size() - start;
  Eigen::MatrixXd regressor(rows, parameter_count(orders, u.cols()));
  for (int i = 1; i <= orders.na; ++i) regressor.col(i - 1) = -y.segment(start - i, rows);
  for (Eigen::Index j = 0; j < u.cols(); ++j) {
    for (int l = 0; l < orders.nb; ++l) {
      regressor.col(orders.na + j * orders.nb + l) =
          u.col(j).segment(start - orders.delay - l, rows);
    }
  }
  return regressor;
}

// The least-squares solution, or nothing when the regressor's numerical rank (in *rank) is
// below its number of columns: then the data cannot tell the parameters apart.
std::optional<Eigen::VectorXd> least_squares(const Eigen::MatrixXd& regressor,
                                             const Eigen::VectorXd& target, Eigen::Index* rank) {
  Eigen::VectorXd scale = regressor.colwise().norm().transpose();
  // A zero column stays zero and is caught by the rank test.
  for (Eigen::Index i = 0; i < scale.size(); ++i) {
    if (scale(i) == 0.0) scale(i) = 1.0;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(regressor.rows(), regressor.cols());
  qr.setThreshold(kRankTolerance);
  qr.compute(regressor * scale.cwiseInverse().asDiagonal());
  *rank = qr.rank();
  if (*rank < regressor.cols()) return std::nullopt;
  return Eigen::VectorXd(qr.solve(target).cwiseQuotient(scale));
}

// An unstable model's simulation may overflow: that is a (very) bad fit, not an error.
double normalized_fit(const Eigen::VectorXd& measured, const Eigen::VectorXd& modelled) {
  const double spread = (measured.array() - measured.mean()).matrix().norm();
  const double error = (measured - modelled).norm();
  if (!std::isfinite(error)) return -std::numeric_limits<double>::infinity();
  return 100.0 * (1.0 - error / spread);
}

bool is_constant(const Eigen::VectorXd& values) {
  return values.size() == 0 || (values.array() == values(0)).all();
}

// Observable canonical form of (beta_0 + .. + beta_n q^-n) / (1 + alpha_1 q^-1 + ..).
void realize(const Eigen::VectorXd& a, const Eigen::MatrixXd& b, ArxOrders orders,
             Identification& result) {
  const int n = history_length(orders);
  const Eigen::Index inputs = b.cols();
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(n);
  alpha.head(orders.na) = a;
  Eigen::MatrixXd beta = Eigen::MatrixXd::Zero(n + 1, inputs);
  beta.middleRows(orders.delay, orders.nb) = b;

  DiscreteStateSpace& model = result.model;
  model.A = Eigen::MatrixXd::Zero(n, n);
  model.C = Eigen::MatrixXd::Zero(1, n);
  if (n > 0) {  // else a static gain: D alone
    model.A.col(0) = -alpha;
    model.A.topRightCorner(n - 1, n - 1).setIdentity();
    model.C(0, 0) = 1.0;
  }
  model.B = beta.bottomRows(n) - alpha * beta.row(0);
  model.D = beta.row(0);
  result.K = -alpha;
}

// Schur-Cohn step-down: 1 + a_1 q^-1 + .. + a_n q^-n has all its roots inside the unit circle
// exactly when every reflection coefficient k_m (the last coefficient of each step-down
// polynomial) has magnitude below 1.
bool is_stable(const Eigen::VectorXd& a) {
  std::vector<double> coefficients(a.data(), a.data() + a.size());
  for (std::size_t m = coefficients.size(); m >= 1; --m) {
    const double reflection = coefficients[m - 1];
    if (!(std::abs(reflection) < 1.0)) return false;
    std::vector<double> lower(m - 1);
    for (std::size_t i = 0; i + 1 < m; ++i) {
      lower[i] = (coefficients[i] - reflection * coefficients[m - 2 - i]) /
                 (1.0 - reflection * reflection);
    }
    coefficients = std::move(lower);
  }
  return true;
}

// Each column run through 1 / A(q), from rest.
Eigen::MatrixXd inverse_filter(const Eigen::VectorXd& a, const Eigen::MatrixXd& signal) {
  Eigen::MatrixXd filtered(signal.rows(), signal.cols());
  for (Eigen::Index k = 0; k < signal.rows(); ++k) {
    filtered.row(k) = signal.row(k);
    for (Eigen::Index i = 1; i <= a.size() && i <= k; ++i) {
      filtered.row(k) -= a(i - 1) * filtered.row(k - i);
    }
  }
  return filtered;
}

// Steiglitz-McBride: with u and y filtered by the current 1 / A(q), the equation error of
// the filtered data is the output error A(q) y / A(q) - B(q) u / A(q) = y - (B / A) u, so
// the least-squares fit on filtered data approaches the output-error model as A settles.
// Consistent under white measurement noise, where plain ARX is biased (its equation error
// A(q) v amplifies the noise v at high frequency, where a fast-sampled system has little
// signal). An unstable A cannot be used as a filter: then the last stable estimate stays.
Eigen::VectorXd refine_towards_output_error(const Eigen::MatrixXd& u, const Eigen::VectorXd& y,
                                            ArxOrders orders, Eigen::VectorXd theta,
                                            bool* converged) {
  constexpr int kMaxIterations = 100;
  constexpr double kConverged = 1e-10;  // relative change of theta
  const Eigen::Index start = history_length(orders);
  // Without poles the equation error already is the output error.
  *converged = orders.na == 0;
  for (int iteration = 0; iteration < kMaxIterations && !*converged; ++iteration) {
    const Eigen::VectorXd a = theta.head(orders.na);
    if (!is_stable(a)) break;
    const Eigen::MatrixXd u_filtered = inverse_filter(a, u);
    const Eigen::VectorXd y_filtered = inverse_filter(a, y);
    Eigen::Index rank = 0;
    const std::optional<Eigen::VectorXd> next =
        least_squares(arx_regressor(u_filtered, y_filtered, orders),
                      y_filtered.segment(start, y.size() - start), &rank);
    if (!next) break;
    // The last iterate's filter was stable; this one's is checked on the next pass.
    if (!is_stable(next->head(orders.na))) break;
    *converged = (*next - theta).norm() <= kConverged * theta.norm();
    theta = *next;
  }
  return theta;
}

// The innovations-form predictor x(k+1) = A x + B u + K (y - C x - D u) from x = 0, whose
// output C x + D u is the one-step-ahead prediction of y.
Eigen::VectorXd one_step_prediction(const Identification& id, const Eigen::MatrixXd& u,
                                    const Eigen::VectorXd& y) {
  const DiscreteStateSpace& model = id.model;
  Eigen::VectorXd state = Eigen::VectorXd::Zero(model.A.rows());
  Eigen::VectorXd prediction(y.size());
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    const auto input = u.row(k).transpose();
    prediction(k) = (model.C * state + model.D * input)(0);
    state = model.A * state + model.B * input + id.K * (y(k) - prediction(k));
  }
  return prediction;
}

// The fit with its realization and fits; nothing when the regression is rank deficient.
std::optional<Identification> fit_arx(const std::string& caller, const Eigen::MatrixXd& u,
                                      const Eigen::VectorXd& y, double sample_time,
                                      ArxOrders orders, ArxNoise noise, Eigen::Index* rank) {
  const int start = history_length(orders);
  const Eigen::Index parameters = parameter_count(orders, u.cols());
  if (y.size() < start + parameters) {
    reject(caller, text(y.size()) + " samples are too few for na = " + std::to_string(orders.na) +
                       ", nb = " + std::to_string(orders.nb) +
                       ", delay = " + std::to_string(orders.delay) + " and " + text(u.cols()) +
                       " input(s): the regression starts at sample " + std::to_string(start) +
                       " and needs at least as many rows as its " + text(parameters) +
                       " parameters, so at least " + text(start + parameters) + " samples");
  }
  const Eigen::VectorXd target = y.segment(start, y.size() - start);
  if (is_constant(target)) {
    reject(caller, "y is constant (" + text(target(0)) + ") over the regressed samples " +
                       std::to_string(start) + " .. " + text(y.size() - 1) +
                       "; expected an output that responds to the input");
  }
  std::optional<Eigen::VectorXd> theta = least_squares(arx_regressor(u, y, orders), target, rank);
  if (!theta) return std::nullopt;
  Identification result;
  if (noise == ArxNoise::output_error) {
    theta = refine_towards_output_error(u, y, orders, *theta, &result.converged);
  }
  result.a = theta->head(orders.na);
  result.b = theta->tail(orders.nb * u.cols()).reshaped(orders.nb, u.cols());
  realize(result.a, result.b, orders, result);
  // The output-error model's noise is white on the output: no feedback from it.
  if (noise == ArxNoise::output_error) result.K.setZero();
  result.model.sample_time = sample_time;
  result.one_step_fit_percent =
      normalized_fit(target, one_step_prediction(result, u, y).tail(target.size()));
  result.initial_state = estimate_initial_state(result.model, u, y);
  result.fit_percent =
      normalized_fit(y, simulate_discrete(result.model, u, &result.initial_state).col(0));
  return result;
}

}  // namespace

Identification identify_arx(const Eigen::MatrixXd& u, const Eigen::VectorXd& y, double sample_time,
                            ArxOrders orders, ArxNoise noise) {
  const std::string caller = "identify_arx";
  check_sample_time(caller, sample_time);
  check_orders(caller, orders);
  check_data(caller, u, y);
  Eigen::Index rank = 0;
  std::optional<Identification> result = fit_arx(caller, u, y, sample_time, orders, noise, &rank);
  if (!result) {
    reject(caller,
           "the regression is rank deficient (numerical rank " + text(rank) + " of " +
               text(parameter_count(orders, u.cols())) +
               " parameters): the input does not excite the system enough (e.g. a constant "
               "input, or a single sine for more than two coefficients) or the orders exceed "
               "what the data support (noise-free data of a lower-order system); expected a "
               "persistently exciting input such as a PRBS or lower orders");
  }
  return *result;
}

Eigen::MatrixXd simulate_discrete(const DiscreteStateSpace& model, const Eigen::MatrixXd& u,
                                  const Eigen::VectorXd* x0) {
  const std::string caller = "simulate_discrete";
  check_model(caller, model);
  if (u.cols() != model.B.cols()) {
    reject(caller, "u has " + text(u.cols()) + " columns but the model has " +
                       text(model.B.cols()) + " inputs; expected one column per input");
  }
  check_finite(caller, "u", u);
  const Eigen::Index n = model.A.rows();
  Eigen::VectorXd state = Eigen::VectorXd::Zero(n);
  if (x0 != nullptr) {
    if (x0->size() != n) {
      reject(caller, "x0 has " + text(x0->size()) + " entries but the model has " + text(n) +
                         " states; expected one per state");
    }
    check_finite(caller, "x0", *x0);
    state = *x0;
  }
  Eigen::MatrixXd output(u.rows(), model.C.rows());
  Eigen::VectorXd next(n);
  for (Eigen::Index k = 0; k < u.rows(); ++k) {
    const auto input = u.row(k).transpose();
    output.row(k) = (model.C * state + model.D * input).transpose();
    next.noalias() = model.A * state;
    next.noalias() += model.B * input;
    state.swap(next);
  }
  return output;
}

double fit_percent(const Eigen::VectorXd& measured, const Eigen::VectorXd& modelled) {
  const std::string caller = "fit_percent";
  if (measured.size() != modelled.size()) {
    reject(caller, "measured has " + text(measured.size()) + " samples but modelled has " +
                       text(modelled.size()) + "; expected equally long signals");
  }
  if (measured.size() == 0) reject(caller, "the signals are empty; expected samples to compare");
  check_finite(caller, "measured", measured);
  check_finite(caller, "modelled", modelled);
  if (is_constant(measured)) {
    reject(caller, "measured is constant (" + text(measured(0)) +
                       "), so the fit (normalized by its spread about the mean) is undefined; "
                       "expected a varying signal");
  }
  return normalized_fit(measured, modelled);
}

Eigen::VectorXd estimate_initial_state(const DiscreteStateSpace& model, const Eigen::MatrixXd& u,
                                       const Eigen::VectorXd& y) {
  const std::string caller = "estimate_initial_state";
  check_model(caller, model);
  if (model.C.rows() != 1) {
    reject(caller, "the model has " + text(model.C.rows()) + " outputs; expected one");
  }
  if (u.rows() != y.size()) {
    reject(caller, "u has " + text(u.rows()) + " samples (rows) but y has " + text(y.size()) +
                       "; expected one row of u per sample of y");
  }
  check_finite(caller, "y", y);
  const Eigen::Index n = model.A.rows();
  if (n == 0 || y.size() == 0) return Eigen::VectorXd::Zero(n);
  // y = O x0 + forced response, O's rows C A^k: least squares in x0. The complete
  // orthogonal decomposition gives the smallest x0 when some states are unobservable.
  Eigen::MatrixXd observability(y.size(), n);
  Eigen::RowVectorXd row = model.C;
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    observability.row(k) = row;
    row = row * model.A;
  }
  // Only a strongly unstable model overflows; its simulation does too, so x0 is moot.
  if (!observability.allFinite()) return Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd free_response = y - simulate_discrete(model, u).col(0);
  return observability.completeOrthogonalDecomposition().solve(free_response);
}

double simulation_fit_percent(const DiscreteStateSpace& model, const Eigen::MatrixXd& u,
                              const Eigen::VectorXd& y) {
  if (is_constant(y)) {
    reject("simulation_fit_percent",
           "y is constant or empty, so the fit (normalized by its spread about the mean) is "
           "undefined; expected a varying output");
  }
  const Eigen::VectorXd x0 = estimate_initial_state(model, u, y);
  return normalized_fit(y, simulate_discrete(model, u, &x0).col(0));
}

ArxOrderSelection select_arx_orders(const Eigen::MatrixXd& u, const Eigen::VectorXd& y,
                                    double sample_time, const ArxOrderSearch& search) {
  const std::string caller = "select_arx_orders";
  check_sample_time(caller, sample_time);
  if (search.max_order < 1) {
    reject(caller, "max_order is " + std::to_string(search.max_order) + "; expected at least 1");
  }
  if (search.delay < 0) {
    reject(caller, "delay is " + std::to_string(search.delay) + "; expected a delay >= 0 samples");
  }
  if (!(search.estimation_fraction > 0.0 && search.estimation_fraction < 1.0)) {
    reject(caller, "estimation_fraction is " + text(search.estimation_fraction) +
                       "; expected a fraction strictly between 0 and 1 (the rest validates)");
  }
  if (!(search.tolerance_percent >= 0.0) || !std::isfinite(search.tolerance_percent)) {
    reject(caller, "tolerance_percent is " + text(search.tolerance_percent) +
                       "; expected a finite value >= 0");
  }
  check_data(caller, u, y);
  const auto split = static_cast<Eigen::Index>(std::round(search.estimation_fraction * y.size()));
  const Eigen::MatrixXd u_estimation = u.topRows(split),
                        u_validation = u.bottomRows(y.size() - split);
  const Eigen::VectorXd y_estimation = y.head(split), y_validation = y.tail(y.size() - split);
  if (is_constant(y_validation)) {
    reject(caller, "y is constant or empty over the validation samples " + text(split) + " .. " +
                       text(y.size() - 1) + "; expected a varying output there");
  }

  ArxOrderSelection selection;
  std::vector<std::optional<Identification>> candidates;
  for (int order = 1; order <= search.max_order; ++order) {
    const ArxOrders orders{order, order, search.delay};
    std::optional<Identification> candidate;
    double score = std::numeric_limits<double>::quiet_NaN();
    Eigen::Index rank = 0;
    if (split >= history_length(orders) + parameter_count(orders, u.cols())) {
      candidate =
          fit_arx(caller, u_estimation, y_estimation, sample_time, orders, search.noise, &rank);
    }
    if (candidate) score = simulation_fit_percent(candidate->model, u_validation, y_validation);
    selection.validation_fit_percent.push_back(score);
    candidates.push_back(std::move(candidate));
  }
  double best = -std::numeric_limits<double>::infinity();
  for (double score : selection.validation_fit_percent) {
    if (!std::isnan(score)) best = std::max(best, score);
  }
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const double score = selection.validation_fit_percent[i];
    if (candidates[i] && score >= best - search.tolerance_percent) {
      selection.orders = {static_cast<int>(i) + 1, static_cast<int>(i) + 1, search.delay};
      selection.identification = std::move(*candidates[i]);
      return selection;
    }
  }
  reject(caller, "no order in 1 .. " + std::to_string(search.max_order) +
                     " gave a full-rank regression on the " + text(split) +
                     " estimation samples; expected a persistently exciting input and enough "
                     "samples");
}

}  // namespace hpsim
