// Goldfarb-Idnani dual active-set QP solver; see qp.hpp for the problem, the method and the
// optimality conditions. One file of about 700 lines on purpose: the input checks (their
// messages name the caller and the offending entry) and the iteration share the problem's
// dimensions and settings, and the iteration's state (active set, the J and R factors,
// their Givens updates) is one object that splitting would only expose.
#include "framework/numerics/qp.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hpsim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A new normal counts as linearly dependent on the active ones when its component outside
// their span (in the metric of H^-1) is below this fraction of its length. Exact
// dependence (a duplicated row, a row equal to a variable bound) leaves ~1e-16; anything
// this close to dependent would need a primal step of more than 1e20 times the violation.
constexpr double kDependenceRatio = 1e-10;

// Asymmetry tolerated in the hessian, relative to its largest entry: enough for products
// such as B' Q B formed in floating point, far below any intentional asymmetry.
constexpr double kSymmetryTolerance = 1e-10;

// Smallest Cholesky pivot squared, relative to the largest diagonal entry, accepted as
// positive definite. A merely semidefinite hessian factors with pivots of rounding size,
// which would make the unconstrained minimizer meaningless.
constexpr double kDefinitenessTolerance = 1e-14;

[[noreturn]] void reject(const char* caller, const std::string& message) {
  throw std::invalid_argument(std::string(caller) + ": " + message);
}

std::string shape(const Eigen::MatrixXd& matrix) {
  return std::to_string(matrix.rows()) + " x " + std::to_string(matrix.cols());
}

std::string number(double value) {
  std::ostringstream stream;
  stream << value;
  return stream.str();
}

std::string entry(const char* field, Eigen::Index index) {
  return std::string("QpProblem.") + field + "(" + std::to_string(index) + ")";
}

void require_size(const char* caller, const char* field, const Eigen::VectorXd& vector,
                  Eigen::Index expected, const char* meaning) {
  if (vector.size() != expected) {
    reject(caller, std::string("QpProblem.") + field + " has " + std::to_string(vector.size()) +
                       " entries, expected " + std::to_string(expected) + " (" + meaning + ")");
  }
}

void require_finite(const char* caller, const char* field, const Eigen::MatrixXd& matrix) {
  for (Eigen::Index j = 0; j < matrix.cols(); ++j) {
    for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
      if (!std::isfinite(matrix(i, j))) {
        const std::string index =
            matrix.cols() == 1 ? std::to_string(i) : std::to_string(i) + ", " + std::to_string(j);
        reject(caller, std::string("QpProblem.") + field + "(" + index +
                           ") = " + number(matrix(i, j)) + ", expected a finite value");
      }
    }
  }
}

// Bounds may be infinite on their own side only: a lower bound of +inf (or an upper bound
// of -inf) is not a constraint anyone means to write, so it is an error, not infeasibility.
void require_bounds(const char* caller, const char* lower_field, const Eigen::VectorXd& lower,
                    const char* upper_field, const Eigen::VectorXd& upper) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (std::isnan(lower(i)) || lower(i) == kInfinity) {
      reject(caller, entry(lower_field, i) + " = " + number(lower(i)) +
                         ", expected a finite value or -inf");
    }
  }
  for (Eigen::Index i = 0; i < upper.size(); ++i) {
    if (std::isnan(upper(i)) || upper(i) == -kInfinity) {
      reject(caller, entry(upper_field, i) + " = " + number(upper(i)) +
                         ", expected a finite value or +inf");
    }
  }
  if (lower.size() != upper.size()) return;  // one side absent: nothing to compare
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (lower(i) > upper(i)) {
      reject(caller, entry(lower_field, i) + " = " + number(lower(i)) + " exceeds " +
                         entry(upper_field, i) + " = " + number(upper(i)) +
                         ", expected lower <= upper");
    }
  }
}

struct Dimensions {
  Eigen::Index variables = 0;
  Eigen::Index rows = 0;
};

void require_square(const char* caller, const Eigen::MatrixXd& hessian) {
  if (hessian.rows() == 0 || hessian.rows() != hessian.cols()) {
    reject(caller,
           "QpProblem.hessian is " + shape(hessian) + ", expected a non-empty square matrix");
  }
}

void require_symmetric(const char* caller, const Eigen::MatrixXd& hessian) {
  const double largest = hessian.cwiseAbs().maxCoeff();
  const double asymmetry = (hessian - hessian.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > kSymmetryTolerance * largest) {
    reject(caller, "QpProblem.hessian is not symmetric (largest |H - H'| entry " +
                       number(asymmetry) + " against largest |H| entry " + number(largest) + ")");
  }
}

std::atomic<std::uint64_t> factorization_count{0};

// The Cholesky factor of a square, finite, symmetric hessian, or a rejection if it is not
// (numerically) positive definite.
Eigen::LLT<Eigen::MatrixXd> factor_hessian(const char* caller, const Eigen::MatrixXd& hessian) {
  factorization_count.fetch_add(1, std::memory_order_relaxed);
  Eigen::LLT<Eigen::MatrixXd> cholesky(hessian);
  const double largest_diagonal = hessian.diagonal().maxCoeff();
  const double smallest_pivot = cholesky.matrixLLT().diagonal().minCoeff();
  if (cholesky.info() != Eigen::Success || !(largest_diagonal > 0.0) ||
      !(smallest_pivot * smallest_pivot > kDefinitenessTolerance * largest_diagonal)) {
    reject(caller,
           "QpProblem.hessian is not positive definite (Cholesky factorization failed or has "
           "a pivot near zero), expected a strictly convex objective");
  }
  return cholesky;
}

// Everything except definiteness, which needs the factorization; `hessian` is the one the
// problem is solved with.
Dimensions validate_problem(const char* caller, const QpProblem& problem,
                            const Eigen::MatrixXd& hessian) {
  require_square(caller, hessian);
  const Eigen::Index n = hessian.rows();
  require_size(caller, "gradient", problem.gradient, n, "the size of hessian");
  const Eigen::MatrixXd& constraints = problem.constraints;
  const Eigen::Index m = constraints.rows();
  if (m > 0 && constraints.cols() != n) {
    reject(caller, "QpProblem.constraints is " + shape(constraints) + ", expected " +
                       std::to_string(n) + " columns (the size of hessian)");
  }
  require_size(caller, "lower", problem.lower, m, "one per row of constraints");
  require_size(caller, "upper", problem.upper, m, "one per row of constraints");
  if (problem.variable_lower.size() != 0) {
    require_size(caller, "variable_lower", problem.variable_lower, n, "the size of hessian, or 0");
  }
  if (problem.variable_upper.size() != 0) {
    require_size(caller, "variable_upper", problem.variable_upper, n, "the size of hessian, or 0");
  }
  require_finite(caller, "hessian", hessian);
  require_finite(caller, "gradient", problem.gradient);
  require_finite(caller, "constraints", constraints);
  require_bounds(caller, "lower", problem.lower, "upper", problem.upper);
  require_bounds(caller, "variable_lower", problem.variable_lower, "variable_upper",
                 problem.variable_upper);
  require_symmetric(caller, hessian);
  return {n, m};
}

void validate_settings(const QpSettings& settings, const Dimensions& dimensions) {
  const char* caller = "solve_qp";
  if (!(settings.tolerance > 0.0) || !std::isfinite(settings.tolerance)) {
    reject(caller, "QpSettings.tolerance = " + number(settings.tolerance) +
                       ", expected a finite positive value");
  }
  if (settings.max_iterations <= 0) {
    reject(caller, "QpSettings.max_iterations = " + std::to_string(settings.max_iterations) +
                       ", expected a positive count");
  }
  if (!settings.warm_start) return;
  const QpWarmStart& warm_start = *settings.warm_start;
  const Eigen::Index m = warm_start.constraint_multipliers.size();
  if (m != 0 && m != dimensions.rows) {
    reject(caller, "QpSettings.warm_start.constraint_multipliers has " + std::to_string(m) +
                       " entries, expected " + std::to_string(dimensions.rows) +
                       " (one per row of constraints) or 0");
  }
  const Eigen::Index n = warm_start.variable_multipliers.size();
  if (n != 0 && n != dimensions.variables) {
    reject(caller, "QpSettings.warm_start.variable_multipliers has " + std::to_string(n) +
                       " entries, expected " + std::to_string(dimensions.variables) +
                       " (the size of hessian) or 0");
  }
}

// Rotates (first, second) onto (norm, 0); returns false when both are already zero.
bool make_rotation(double& first, double& second, double& cosine, double& sine) {
  const double norm = std::hypot(first, second);
  if (norm == 0.0) return false;
  cosine = first / norm;
  sine = second / norm;
  first = norm;
  second = 0.0;
  return true;
}

// Replaces columns (a, b) of `matrix` by (c a + s b, -s a + c b).
void rotate_columns(Eigen::MatrixXd& matrix, Eigen::Index a, Eigen::Index b, double cosine,
                    double sine) {
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    const double first = matrix(i, a);
    const double second = matrix(i, b);
    matrix(i, a) = cosine * first + sine * second;
    matrix(i, b) = -sine * first + cosine * second;
  }
}

// The constraints are handled as "sides": side 2k is the lower bound of constraint k and
// side 2k + 1 its upper bound, where constraints 0..m-1 are the rows of G and m..m+n-1 the
// variables. Each side is written as the inequality  normal' x >= offset  with
// normal = +-a_k, so that all of them look alike to the method.
class DualActiveSetSolver {
 public:
  DualActiveSetSolver(const QpProblem& problem, const Eigen::MatrixXd& hessian,
                      const QpSettings& settings, const Eigen::LLT<Eigen::MatrixXd>& cholesky)
      : problem_(problem),
        hessian_(hessian),
        settings_(settings),
        n_(hessian.rows()),
        m_(problem.constraints.rows()),
        lower_(m_ + n_),
        upper_(m_ + n_),
        normal_norms_(m_ + n_),
        values_(m_ + n_),
        is_equality_(m_ + n_, false),
        has_active_side_(m_ + n_, false),
        is_guessed_(2 * (m_ + n_), false),
        is_implied_(2 * (m_ + n_), false),
        x_(n_),
        inverse_factor_(n_, n_),
        triangle_(n_, n_),
        transformed_normal_(n_),
        primal_step_(n_),
        dual_step_(n_),
        multipliers_(n_),
        stationarity_residual_(n_),
        active_residual_(n_),
        refinement_step_(n_),
        saved_x_(n_),
        saved_multipliers_(n_),
        active_(n_, -1) {
    if (m_ > 0) {
      lower_.head(m_) = problem.lower;
      upper_.head(m_) = problem.upper;
      normal_norms_.head(m_) = problem.constraints.rowwise().norm();
    }
    lower_.tail(n_) = problem.variable_lower.size() == 0 ? Eigen::VectorXd::Constant(n_, -kInfinity)
                                                         : problem.variable_lower;
    upper_.tail(n_) = problem.variable_upper.size() == 0 ? Eigen::VectorXd::Constant(n_, kInfinity)
                                                         : problem.variable_upper;
    normal_norms_.tail(n_).setOnes();
    implied_sides_.reserve(2 * (m_ + n_));
    for (Eigen::Index k = 0; k < m_ + n_; ++k) {
      is_equality_[k] = lower_(k) == upper_(k);
    }
    if (settings.warm_start) {
      mark_guesses(settings.warm_start->constraint_multipliers, 0);
      mark_guesses(settings.warm_start->variable_multipliers, m_);
    }
    // Unconstrained minimizer, and J = L^-T so that J' H J = I with nothing active.
    x_ = cholesky.solve(-problem.gradient);
    inverse_factor_.setIdentity();
    cholesky.matrixU().solveInPlace(inverse_factor_);
    triangle_.setZero();
  }

  QpResult solve() {
    QpStatus status = add_equalities();
    while (status == QpStatus::kSolved) {
      const Eigen::Index side = select_violated_side();
      if (side < 0) break;
      const AddOutcome outcome = add_side(side, false);
      if (outcome == AddOutcome::kImplied) {
        // Violated by rounding only; it stays implied for as long as nothing is dropped.
        is_implied_[side] = true;
        implied_sides_.push_back(side);
      }
      status = to_status(outcome);
    }
    if (status == QpStatus::kSolved) refine();
    return make_result(status);
  }

 private:
  // kImplied: the side depends on the active ones and holds wherever they do.
  enum class AddOutcome { kAdded, kImplied, kInfeasible, kMaxIterations };

  static QpStatus to_status(AddOutcome outcome) {
    switch (outcome) {
      case AddOutcome::kInfeasible:
        return QpStatus::kInfeasible;
      case AddOutcome::kMaxIterations:
        return QpStatus::kMaxIterations;
      case AddOutcome::kAdded:
      case AddOutcome::kImplied:
        break;
    }
    return QpStatus::kSolved;
  }

  void mark_guesses(const Eigen::VectorXd& multipliers, Eigen::Index first_constraint) {
    for (Eigen::Index i = 0; i < multipliers.size(); ++i) {
      const Eigen::Index side = 2 * (first_constraint + i);
      if (multipliers(i) < 0.0) is_guessed_[side] = true;
      if (multipliers(i) > 0.0) is_guessed_[side + 1] = true;
    }
  }

  static Eigen::Index constraint_of(Eigen::Index side) { return side / 2; }
  static bool is_upper(Eigen::Index side) { return side % 2 == 1; }

  double bound(Eigen::Index side) const {
    const Eigen::Index k = constraint_of(side);
    return is_upper(side) ? upper_(k) : lower_(k);
  }

  double constraint_value(Eigen::Index k) const {
    return k < m_ ? problem_.constraints.row(k).dot(x_) : x_(k - m_);
  }

  // normal' x - offset: positive when the side is satisfied with room to spare.
  double slack(Eigen::Index side, double value) const {
    return is_upper(side) ? bound(side) - value : value - bound(side);
  }

  // The side as  normal' x >= offset.
  double offset(Eigen::Index side) const { return is_upper(side) ? -bound(side) : bound(side); }

  double violation_threshold(Eigen::Index side) const {
    return settings_.tolerance * (1.0 + std::abs(bound(side)));
  }

  // d = J' normal: the normal in the coordinates where H is the identity, split by J into
  // its part in the span of the active normals (head) and the part outside (tail).
  void transform_normal(Eigen::Index side) {
    const Eigen::Index k = constraint_of(side);
    if (k < m_) {
      transformed_normal_.noalias() =
          inverse_factor_.transpose() * problem_.constraints.row(k).transpose();
    } else {
      transformed_normal_ = inverse_factor_.row(k - m_).transpose();
    }
    if (is_upper(side)) transformed_normal_ = -transformed_normal_;
  }

  // Equalities go first because the method never drops them; which side represents one is
  // chosen so that it starts out violated (or exactly satisfied), as an added side must.
  QpStatus add_equalities() {
    for (Eigen::Index k = 0; k < m_ + n_; ++k) {
      if (!is_equality_[k]) continue;
      const Eigen::Index lower_side = 2 * k;
      const Eigen::Index side = constraint_value(k) > lower_(k) ? lower_side + 1 : lower_side;
      const AddOutcome outcome = add_side(side, true);
      if (outcome != AddOutcome::kAdded && outcome != AddOutcome::kImplied) {
        return to_status(outcome);
      }
      // Only equalities are active so far, and none of them may limit a partial step.
      equality_count_ = active_count_;
    }
    return QpStatus::kSolved;
  }

  // The most violated side, by distance to its hyperplane, among those not yet active;
  // sides guessed by the warm start take precedence. Returns -1 when all are satisfied.
  Eigen::Index select_violated_side() {
    if (m_ > 0) values_.head(m_).noalias() = problem_.constraints * x_;
    values_.tail(n_) = x_;
    Eigen::Index chosen = -1;
    double chosen_distance = 0.0;
    bool chosen_guessed = false;
    for (Eigen::Index k = 0; k < m_ + n_; ++k) {
      if (is_equality_[k] || has_active_side_[k]) continue;
      for (const Eigen::Index side : {2 * k, 2 * k + 1}) {
        if (std::isinf(bound(side)) || is_implied_[side]) continue;
        const double violation = -slack(side, values_(k));
        if (!(violation > violation_threshold(side))) continue;
        // A zero row cannot be moved at all; ranking it first finds that out at once.
        const double distance = violation / std::max(normal_norms_(k), 1e-300);
        const bool guessed = is_guessed_[side];
        if ((guessed && !chosen_guessed) ||
            (guessed == chosen_guessed && distance > chosen_distance)) {
          chosen = side;
          chosen_distance = distance;
          chosen_guessed = guessed;
        }
      }
    }
    return chosen;
  }

  // One Goldfarb-Idnani outer step: move x and the multipliers until `side` holds with
  // equality, dropping every active inequality whose multiplier reaches zero on the way.
  AddOutcome add_side(Eigen::Index side, bool equality) {
    double added_multiplier = 0.0;
    for (;;) {
      if (iterations_ >= settings_.max_iterations) return AddOutcome::kMaxIterations;
      transform_normal(side);
      const Eigen::Index active = active_count_;
      const Eigen::Index free = n_ - active;
      // z = J2 J2' normal: the H-conjugate direction that leaves the active sides on their
      // bounds; r = R^-1 J1' normal: how fast the active multipliers must fall to keep
      // stationarity while the new multiplier grows.
      primal_step_.noalias() = inverse_factor_.rightCols(free) * transformed_normal_.tail(free);
      dual_step_.head(active) = transformed_normal_.head(active);
      triangle_.topLeftCorner(active, active)
          .triangularView<Eigen::Upper>()
          .solveInPlace(dual_step_.head(active));

      double partial_step = kInfinity;
      Eigen::Index blocking = -1;
      for (Eigen::Index j = equality_count_; j < active; ++j) {
        if (dual_step_(j) > 0.0 && multipliers_(j) < partial_step * dual_step_(j)) {
          partial_step = multipliers_(j) / dual_step_(j);
          blocking = j;
        }
      }
      const double curvature = transformed_normal_.tail(free).squaredNorm();  // = normal' z
      const bool dependent =
          curvature <= kDependenceRatio * kDependenceRatio * transformed_normal_.squaredNorm();
      // Only before anything has moved: once a multiplier has been given to this side,
      // stationarity needs it added. (After a drop it is independent anyway: the active
      // normals are, so the dropped one was needed to express it.)
      if (dependent && added_multiplier == 0.0 && is_implied(side, equality)) {
        return AddOutcome::kImplied;
      }
      const double violation = -slack(side, constraint_value(constraint_of(side)));
      const double full_step = dependent ? kInfinity : std::max(violation, 0.0) / curvature;
      if (full_step == kInfinity && partial_step == kInfinity) {
        // The normal is a non-negative combination of active normals (plus equalities), so
        // no x can satisfy this side together with them: the dual is unbounded.
        return AddOutcome::kInfeasible;
      }
      const double step = std::min(full_step, partial_step);
      if (!dependent) x_.noalias() += step * primal_step_;
      multipliers_.head(active).noalias() -= step * dual_step_.head(active);
      // Rounding must not leave an inequality multiplier slightly negative.
      for (Eigen::Index j = equality_count_; j < active; ++j) {
        multipliers_(j) = std::max(multipliers_(j), 0.0);
      }
      added_multiplier += step;
      ++iterations_;
      if (full_step <= partial_step) {
        append_active(side, added_multiplier);
        return AddOutcome::kAdded;
      }
      remove_active(blocking);
    }
  }

  // For a normal that is the combination N r of the active normals, the side's slack is
  // r' offsets - offset on every point where the active sides hold with equality. Judging
  // consistency by that, rather than by the slack at x, keeps rounding errors in x, which
  // a large r amplifies, from being taken for an inconsistency (a false "infeasible"), or
  // from swapping a constraint with its duplicate over and over.
  bool is_implied(Eigen::Index side, bool equality) const {
    double implied_slack = -offset(side);
    double magnitude = 1.0 + std::abs(offset(side));
    for (Eigen::Index j = 0; j < active_count_; ++j) {
      const double term = dual_step_(j) * offset(active_[j]);
      implied_slack += term;
      magnitude += std::abs(term);
    }
    // An equality is two-sided, so it fails whichever way the slack is off.
    const double implied_violation = equality ? std::abs(implied_slack) : -implied_slack;
    return implied_violation <= settings_.tolerance * magnitude;
  }

  // Residuals of the KKT system of the active set, H x + g = N u and N' x = offsets, into
  // stationarity_residual_ (n, as -(H x + g - N u)) and active_residual_ (active count).
  void evaluate_active_residuals() {
    stationarity_residual_.noalias() = -problem_.gradient;
    stationarity_residual_.noalias() -= hessian_ * x_;
    for (Eigen::Index j = 0; j < active_count_; ++j) {
      const Eigen::Index side = active_[j];
      const Eigen::Index k = constraint_of(side);
      const double sign = is_upper(side) ? -1.0 : 1.0;
      if (k < m_) {
        stationarity_residual_.noalias() +=
            (sign * multipliers_(j)) * problem_.constraints.row(k).transpose();
      } else {
        stationarity_residual_(k - m_) += sign * multipliers_(j);
      }
      active_residual_(j) = offset(side) - sign * constraint_value(k);
    }
  }

  // Iterative refinement of the final point. With a nearly singular hessian the
  // unconstrained minimizer is huge, and x, travelling from there to a moderate solution,
  // keeps the absolute rounding of the large values: far more error than the final active
  // set itself implies. A correction from the KKT system of that active set, solved with the
  // factorization at hand and residuals evaluated at the now moderate x, removes it:
  //   H dx - N du = r_s,  N' dx = r_a.
  // With dx = J y and J' N = [R; 0]:  R' y1 = r_a,  y2 = (J' r_s)_2,  R du = y1 - (J' r_s)_1.
  // A correction is kept only if it shrinks both residuals, so it can never do harm.
  void refine() {
    const Eigen::Index active = active_count_;
    const Eigen::Index free = n_ - active;
    evaluate_active_residuals();
    double stationarity = stationarity_residual_.lpNorm<Eigen::Infinity>();
    double feasibility = active_residual_.head(active).lpNorm<Eigen::Infinity>();
    for (int sweep = 0; sweep < 3 && (stationarity > 0.0 || feasibility > 0.0); ++sweep) {
      saved_x_ = x_;
      saved_multipliers_.head(active) = multipliers_.head(active);
      const auto triangle = triangle_.topLeftCorner(active, active).triangularView<Eigen::Upper>();
      transformed_normal_.noalias() = inverse_factor_.transpose() * stationarity_residual_;
      refinement_step_.head(active) = active_residual_.head(active);
      triangle.transpose().solveInPlace(refinement_step_.head(active));
      dual_step_.head(active) = refinement_step_.head(active) - transformed_normal_.head(active);
      triangle.solveInPlace(dual_step_.head(active));
      refinement_step_.tail(free) = transformed_normal_.tail(free);
      x_.noalias() += inverse_factor_ * refinement_step_;
      multipliers_.head(active) += dual_step_.head(active);
      evaluate_active_residuals();
      const double refined_stationarity = stationarity_residual_.lpNorm<Eigen::Infinity>();
      const double refined_feasibility = active_residual_.head(active).lpNorm<Eigen::Infinity>();
      const bool better =
          refined_stationarity <= stationarity && refined_feasibility <= feasibility &&
          (refined_stationarity < stationarity || refined_feasibility < feasibility);
      if (!better) {
        x_ = saved_x_;
        multipliers_.head(active) = saved_multipliers_.head(active);
        break;
      }
      stationarity = refined_stationarity;
      feasibility = refined_feasibility;
    }
    for (Eigen::Index j = equality_count_; j < active; ++j) {
      multipliers_(j) = std::max(multipliers_(j), 0.0);
    }
  }

  // Rotates the tail of d = J' normal onto its first entry, so that J' N stays [R; 0] with
  // the new normal as the last column of R.
  void append_active(Eigen::Index side, double multiplier) {
    const Eigen::Index active = active_count_;
    double cosine = 1.0, sine = 0.0;
    for (Eigen::Index i = n_ - 1; i > active; --i) {
      if (make_rotation(transformed_normal_(i - 1), transformed_normal_(i), cosine, sine)) {
        rotate_columns(inverse_factor_, i - 1, i, cosine, sine);
      }
    }
    triangle_.col(active).head(active + 1) = transformed_normal_.head(active + 1);
    active_[active] = side;
    multipliers_(active) = multiplier;
    has_active_side_[constraint_of(side)] = true;
    ++active_count_;
  }

  // Deleting column `position` of R leaves it upper Hessenberg from there on; rotations of
  // neighbouring rows (and the matching columns of J) make it triangular again.
  void remove_active(Eigen::Index position) {
    const Eigen::Index last = active_count_ - 1;
    has_active_side_[constraint_of(active_[position])] = false;
    // What the dropped side helped to imply may no longer hold.
    for (const Eigen::Index side : implied_sides_) is_implied_[side] = false;
    implied_sides_.clear();
    for (Eigen::Index j = position; j < last; ++j) {
      triangle_.col(j).head(j + 2) = triangle_.col(j + 1).head(j + 2);
      active_[j] = active_[j + 1];
      multipliers_(j) = multipliers_(j + 1);
    }
    double cosine = 1.0, sine = 0.0;
    for (Eigen::Index j = position; j < last; ++j) {
      if (!make_rotation(triangle_(j, j), triangle_(j + 1, j), cosine, sine)) continue;
      for (Eigen::Index col = j + 1; col < last; ++col) {
        const double first = triangle_(j, col);
        const double second = triangle_(j + 1, col);
        triangle_(j, col) = cosine * first + sine * second;
        triangle_(j + 1, col) = -sine * first + cosine * second;
      }
      rotate_columns(inverse_factor_, j, j + 1, cosine, sine);
    }
    active_[last] = -1;
    active_count_ = last;
  }

  QpResult make_result(QpStatus status) const {
    QpResult result;
    result.status = status;
    result.x = x_;
    result.constraint_multipliers = Eigen::VectorXd::Zero(m_);
    result.variable_multipliers = Eigen::VectorXd::Zero(n_);
    for (Eigen::Index j = 0; j < active_count_; ++j) {
      const Eigen::Index side = active_[j];
      const Eigen::Index k = constraint_of(side);
      // In >= form H x + g = sum u_j normal_j; the public sign convention puts the upper
      // side's multiplier positive and the lower side's negative.
      const double signed_multiplier = is_upper(side) ? multipliers_(j) : -multipliers_(j);
      if (k < m_) {
        result.constraint_multipliers(k) = signed_multiplier;
      } else {
        result.variable_multipliers(k - m_) = signed_multiplier;
      }
    }
    result.iterations = iterations_;
    return result;
  }

  const QpProblem& problem_;
  const Eigen::MatrixXd& hessian_;
  const QpSettings& settings_;
  const Eigen::Index n_;
  const Eigen::Index m_;
  // Per constraint (rows of G, then variables).
  Eigen::VectorXd lower_, upper_, normal_norms_, values_;
  std::vector<bool> is_equality_, has_active_side_;
  std::vector<bool> is_guessed_;  // per side
  std::vector<bool> is_implied_;  // per side; see is_implied()
  std::vector<Eigen::Index> implied_sides_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd inverse_factor_;  // J
  Eigen::MatrixXd triangle_;        // R, upper triangular in its top-left active x active block
  Eigen::VectorXd transformed_normal_, primal_step_, dual_step_;
  Eigen::VectorXd multipliers_;  // of the active sides, in >= form (>= 0 for inequalities)
  // Work space of refine().
  Eigen::VectorXd stationarity_residual_, active_residual_, refinement_step_, saved_x_,
      saved_multipliers_;
  std::vector<Eigen::Index> active_;
  Eigen::Index active_count_ = 0;
  Eigen::Index equality_count_ = 0;
  int iterations_ = 0;
};

}  // namespace

QpResult solve_qp(const QpProblem& problem, const QpSettings& settings) {
  const Dimensions dimensions = validate_problem("solve_qp", problem, problem.hessian);
  validate_settings(settings, dimensions);
  const Eigen::LLT<Eigen::MatrixXd> cholesky = factor_hessian("solve_qp", problem.hessian);
  DualActiveSetSolver solver(problem, problem.hessian, settings, cholesky);
  return solver.solve();
}

QpHessian::QpHessian(Eigen::MatrixXd hessian) : matrix_(std::move(hessian)) {
  const char* caller = "QpHessian";
  require_square(caller, matrix_);
  require_finite(caller, "hessian", matrix_);
  require_symmetric(caller, matrix_);
  factor_ = factor_hessian(caller, matrix_);
}

QpResult solve_qp(const QpProblem& problem, const QpHessian& hessian, const QpSettings& settings) {
  if (problem.hessian.size() != 0) {
    reject("solve_qp", "QpProblem.hessian is " + shape(problem.hessian) +
                           ", expected it empty when the hessian is given as a QpHessian");
  }
  const Dimensions dimensions = validate_problem("solve_qp", problem, hessian.matrix());
  validate_settings(settings, dimensions);
  DualActiveSetSolver solver(problem, hessian.matrix(), settings, hessian.factor());
  return solver.solve();
}

std::uint64_t qp_hessian_factorizations() {
  return factorization_count.load(std::memory_order_relaxed);
}

KktResidual kkt_residual(const QpProblem& problem, const QpResult& result) {
  const char* caller = "kkt_residual";
  const Dimensions dimensions = validate_problem(caller, problem, problem.hessian);
  const Eigen::Index n = dimensions.variables;
  const Eigen::Index m = dimensions.rows;
  if (result.x.size() != n) {
    reject(caller, "QpResult.x has " + std::to_string(result.x.size()) + " entries, expected " +
                       std::to_string(n));
  }
  if (result.constraint_multipliers.size() != m) {
    reject(caller, "QpResult.constraint_multipliers has " +
                       std::to_string(result.constraint_multipliers.size()) +
                       " entries, expected " + std::to_string(m));
  }
  if (result.variable_multipliers.size() != n) {
    reject(caller, "QpResult.variable_multipliers has " +
                       std::to_string(result.variable_multipliers.size()) + " entries, expected " +
                       std::to_string(n));
  }

  KktResidual residual;
  Eigen::VectorXd stationarity =
      problem.hessian * result.x + problem.gradient + result.variable_multipliers;
  Eigen::VectorXd values(m);
  if (m > 0) {
    stationarity.noalias() += problem.constraints.transpose() * result.constraint_multipliers;
    values = problem.constraints * result.x;
  }
  residual.stationarity = stationarity.cwiseAbs().maxCoeff();

  // Each side's multiplier is the positive part (upper) or negative part (lower) of the
  // signed one; on an infinite bound it must vanish, on a finite one it pairs with the slack.
  const auto accumulate = [&residual](double value, double lower, double upper, double multiplier) {
    residual.primal_infeasibility =
        std::max({residual.primal_infeasibility, lower - value, value - upper});
    const double upper_multiplier = std::max(multiplier, 0.0);
    const double lower_multiplier = std::max(-multiplier, 0.0);
    if (upper == kInfinity) {
      residual.dual_infeasibility = std::max(residual.dual_infeasibility, upper_multiplier);
    } else {
      residual.complementarity =
          std::max(residual.complementarity, upper_multiplier * std::abs(upper - value));
    }
    if (lower == -kInfinity) {
      residual.dual_infeasibility = std::max(residual.dual_infeasibility, lower_multiplier);
    } else {
      residual.complementarity =
          std::max(residual.complementarity, lower_multiplier * std::abs(value - lower));
    }
  };
  for (Eigen::Index i = 0; i < m; ++i) {
    accumulate(values(i), problem.lower(i), problem.upper(i), result.constraint_multipliers(i));
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const double lower =
        problem.variable_lower.size() == 0 ? -kInfinity : problem.variable_lower(j);
    const double upper = problem.variable_upper.size() == 0 ? kInfinity : problem.variable_upper(j);
    accumulate(result.x(j), lower, upper, result.variable_multipliers(j));
  }
  return residual;
}

}  // namespace hpsim
