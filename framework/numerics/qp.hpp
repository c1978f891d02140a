// Dense, strictly convex quadratic programming, sized for model-predictive control
// (tens of variables, up to a few hundred constraint rows, one solve per sample).
//
// Problem
//   minimize    1/2 x' H x + g' x
//   subject to  lower <= G x <= upper,  variable_lower <= x <= variable_upper,
// with H symmetric positive definite, so the minimizer is unique whenever the feasible set
// is non-empty. Bounds may be infinite; lower == upper makes a row (or variable) an
// equality.
//
// Optimality (KKT) conditions, with signed multipliers y (one per row of G) and w (one per
// variable), positive when the upper bound is active and negative when the lower one is:
//   stationarity      H x + g + G' y + w = 0
//   primal feasible   lower <= G x <= upper,  variable_lower <= x <= variable_upper
//   dual feasible     y_i <= 0 if upper_i = +inf,  y_i >= 0 if lower_i = -inf  (w alike)
//   complementarity   max(y_i, 0) (upper_i - G_i x) = 0,  min(y_i, 0) (G_i x - lower_i) = 0
// Because H is positive definite these conditions are also sufficient.
//
// Method: the dual active-set method of Goldfarb and Idnani (Math. Programming 27, 1983).
// It starts at the unconstrained minimizer -H^-1 g and repeatedly picks a violated
// constraint and moves, along a direction that keeps the active constraints satisfied with
// equality, until that constraint is satisfied, dropping active constraints whose
// multipliers would turn negative on the way. Every iterate is dual feasible, the dual
// objective never decreases, and the active set is factored as J' N = [R; 0] with
// J' H J = I (H = L L', J starts as L^-T), updated by Givens rotations in O(n^2) per step.
// The method therefore
//   - needs no feasible starting point (no phase 1),
//   - ends at the exact minimizer over its final active set (no interior-point or ADMM
//     style approximation), so the answer is exact up to rounding,
//   - detects infeasibility rigorously: a violated constraint whose normal lies in the cone
//     of the active normals cannot be satisfied (Farkas), and the solve stops.
// Each side of a two-sided row is a separate inequality; at most one side of a row with
// lower < upper can be active. Equalities are added first and never dropped. A solve costs
// one Cholesky factorization (n^3 / 3) plus O(n^2 + m n) per iteration, typically about
// one iteration per active constraint; apart from the result and a fixed set of work
// arrays allocated up front it allocates nothing.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>

namespace hpsim {

struct QpProblem {
  Eigen::MatrixXd hessian;         // n x n, symmetric positive definite
  Eigen::VectorXd gradient;        // n
  Eigen::MatrixXd constraints;     // m x n; m may be 0 (also as an empty 0 x 0 matrix)
  Eigen::VectorXd lower;           // m, entries finite or -inf
  Eigen::VectorXd upper;           // m, entries finite or +inf
  Eigen::VectorXd variable_lower;  // n, or empty for no lower bounds; entries finite or -inf
  Eigen::VectorXd variable_upper;  // n, or empty for no upper bounds; entries finite or +inf
};

enum class QpStatus { kSolved, kInfeasible, kMaxIterations };

// A guess of the active set, in the sign convention of QpResult: a positive multiplier
// means "upper side active", negative "lower side active", zero "inactive". Only the signs
// are used. The dual method cannot start from a primal point, so instead of an x the warm
// start tells it which violated constraints to add first; with the previous sample's
// active set that usually removes all the drops of a cold start. Either vector may be empty
// (no guess for those constraints).
struct QpWarmStart {
  Eigen::VectorXd constraint_multipliers;  // m or empty
  Eigen::VectorXd variable_multipliers;    // n or empty
};

struct QpSettings {
  // A side counts as violated when it is off its bound by more than
  // tolerance * (1 + |bound|), so the solution satisfies every constraint to that margin.
  // The same relative tolerance decides whether a side that is a linear combination of
  // active ones (a duplicated row, a redundant equality) is consistent with them; that is
  // judged from the bounds alone, not from x, so rounding in x never passes for
  // infeasibility.
  double tolerance = 1e-9;
  // Each constraint added to or dropped from the active set is one iteration.
  int max_iterations = 1000;
  std::optional<QpWarmStart> warm_start;
};

struct QpResult {
  QpStatus status = QpStatus::kMaxIterations;
  // For kInfeasible and kMaxIterations: the last iterate, which may violate constraints and
  // whose multipliers certify nothing.
  Eigen::VectorXd x;
  Eigen::VectorXd constraint_multipliers;  // m, > 0 upper side active, < 0 lower side active
  Eigen::VectorXd variable_multipliers;    // n, same sign convention
  int iterations = 0;
};

// Throws std::invalid_argument, naming the field, for dimension mismatches, non-finite data,
// lower > upper, a lower bound of +inf or an upper bound of -inf, a hessian that is not
// symmetric or not (numerically) positive definite, and invalid settings.
QpResult solve_qp(const QpProblem& problem, const QpSettings& settings = {});

// A hessian checked and Cholesky-factored once, for a sequence of problems that share it
// (an MPC with constant weights): the factorization is the n^3/3 part of a solve that the
// overload of solve_qp below then skips.
class QpHessian {
 public:
  // Throws std::invalid_argument as solve_qp does for a hessian that is not a non-empty,
  // finite, symmetric, positive definite matrix.
  explicit QpHessian(Eigen::MatrixXd hessian);
  const Eigen::MatrixXd& matrix() const { return matrix_; }
  const Eigen::LLT<Eigen::MatrixXd>& factor() const { return factor_; }

 private:
  Eigen::MatrixXd matrix_;
  Eigen::LLT<Eigen::MatrixXd> factor_;
};

// The same solve with the hessian given factored; problem.hessian must then be empty (it
// would be a second, possibly different, hessian).
QpResult solve_qp(const QpProblem& problem, const QpHessian& hessian,
                  const QpSettings& settings = {});

// Hessians Cholesky-factored so far in this process, by solve_qp without a QpHessian (one
// per call) and by QpHessian: lets a caller's tests check that it reuses its factor.
std::uint64_t qp_hessian_factorizations();

// How far `result` is from satisfying the KKT conditions above, each as a max-norm in the
// units of the problem (no scaling): |H x + g + G' y + w|, the largest bound violation, the
// largest multiplier of the wrong sign for an infinite bound, and the largest
// |multiplier * slack| of a side. Throws std::invalid_argument if the sizes do not fit.
struct KktResidual {
  double stationarity = 0.0;
  double primal_infeasibility = 0.0;
  double dual_infeasibility = 0.0;
  double complementarity = 0.0;
};

KktResidual kkt_residual(const QpProblem& problem, const QpResult& result);

}  // namespace hpsim
