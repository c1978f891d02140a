// The dense QP solver against mathematics: closed forms (unconstrained minimizer, clamping,
// equality-constrained KKT systems), the KKT conditions on random problems, and brute-force
// enumeration of active sets, which finds the exact optimum of a small QP independently.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/numerics/qp.hpp"

namespace {

using hpsim::kkt_residual;
using hpsim::KktResidual;
using hpsim::QpProblem;
using hpsim::QpResult;
using hpsim::QpSettings;
using hpsim::QpStatus;
using hpsim::QpWarmStart;
using hpsim::solve_qp;

constexpr double kInf = std::numeric_limits<double>::infinity();

double objective(const QpProblem& problem, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(problem.hessian * x) + problem.gradient.dot(x);
}

std::string scientific(double value) {
  std::ostringstream stream;
  stream << std::scientific << std::setprecision(2) << value;
  return stream.str();
}

double largest(const KktResidual& residual) {
  return std::max({residual.stationarity, residual.primal_infeasibility,
                   residual.dual_infeasibility, residual.complementarity});
}

Eigen::VectorXd random_vector(std::mt19937& rng, Eigen::Index size, double scale) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::VectorXd vector(size);
  for (Eigen::Index i = 0; i < size; ++i) vector(i) = normal(rng);
  return vector;
}

Eigen::MatrixXd random_matrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd matrix(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) matrix(i, j) = normal(rng);
  }
  return matrix;
}

Eigen::MatrixXd random_positive_definite(std::mt19937& rng, Eigen::Index n) {
  const Eigen::MatrixXd factor = random_matrix(rng, n, n);
  return factor * factor.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

// Bounds on `value` of a random kind: one-sided, two-sided, an equality, or none. Sometimes
// the bound passes exactly through `value`, so that the reference point sits on it and
// solutions with degenerate (weakly active) constraints occur.
void random_bounds(std::mt19937& rng, double value, double& lower, double& upper) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto margin = [&] { return unit(rng) < 0.15 ? 0.0 : unit(rng); };
  const double kind = unit(rng);
  lower = -kInf;
  upper = kInf;
  if (kind < 0.3) {
    lower = value - margin();
  } else if (kind < 0.6) {
    upper = value + margin();
  } else if (kind < 0.85) {
    lower = value - margin();
    upper = value + margin();
  } else if (kind < 0.95) {
    lower = upper = value;
  }
}

// A problem that is feasible by construction: every bound is placed around the values of
// one random point. Some rows duplicate or negate an earlier row, or repeat a variable, so
// that dependent constraints are exercised too.
QpProblem random_feasible_problem(std::mt19937& rng, Eigen::Index n, Eigen::Index m,
                                  bool with_variable_bounds) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  QpProblem problem;
  problem.hessian = random_positive_definite(rng, n);
  problem.gradient = random_vector(rng, n, 3.0);
  problem.constraints = random_matrix(rng, m, n);
  for (Eigen::Index i = 1; i < m; ++i) {
    const double kind = unit(rng);
    if (kind < 0.1) {
      problem.constraints.row(i) = -2.0 * problem.constraints.row(i - 1);
    } else if (kind < 0.2) {
      problem.constraints.row(i) = Eigen::RowVectorXd::Unit(n, i % n);
    }
  }
  const Eigen::VectorXd point = random_vector(rng, n, 1.0);
  const Eigen::VectorXd values = problem.constraints * point;
  problem.lower.resize(m);
  problem.upper.resize(m);
  for (Eigen::Index i = 0; i < m; ++i)
    random_bounds(rng, values(i), problem.lower(i), problem.upper(i));
  if (with_variable_bounds) {
    problem.variable_lower.resize(n);
    problem.variable_upper.resize(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      random_bounds(rng, point(j), problem.variable_lower(j), problem.variable_upper(j));
    }
  }
  return problem;
}

// The exact optimum by exhaustion: for every assignment of each constraint to inactive, at
// its lower or at its upper bound, solve the equality-constrained QP
//   [H A'; A 0] [x; nu] = [-g; b]
// and keep the best feasible x. The optimum is the solution for some active set with
// independent normals, so skipping singular systems loses nothing. Returns false if no
// assignment is feasible, i.e. the problem is infeasible.
bool brute_force_optimum(const QpProblem& problem, Eigen::VectorXd& best_x, double& best_value) {
  const Eigen::Index n = problem.hessian.rows();
  const Eigen::Index m = problem.constraints.rows();
  const bool boxed = problem.variable_lower.size() == n;
  Eigen::MatrixXd rows(m + (boxed ? n : 0), n);
  Eigen::VectorXd lower(rows.rows()), upper(rows.rows());
  if (m > 0) rows.topRows(m) = problem.constraints;
  lower.head(m) = problem.lower;
  upper.head(m) = problem.upper;
  if (boxed) {
    rows.bottomRows(n).setIdentity();
    lower.tail(n) = problem.variable_lower;
    upper.tail(n) = problem.variable_upper;
  }
  const Eigen::Index count = rows.rows();
  const auto feasible = [&](const Eigen::VectorXd& x) {
    const Eigen::VectorXd values = rows * x;
    for (Eigen::Index i = 0; i < count; ++i) {
      if (values(i) < lower(i) - 1e-9 * (1 + std::abs(lower(i)))) return false;
      if (values(i) > upper(i) + 1e-9 * (1 + std::abs(upper(i)))) return false;
    }
    return true;
  };
  best_value = kInf;
  std::vector<int> state(count, 0);  // 0 inactive, 1 at lower, 2 at upper
  for (;;) {
    std::vector<Eigen::Index> active;
    Eigen::VectorXd targets(count);
    bool meaningful = true;
    for (Eigen::Index i = 0; i < count; ++i) {
      if (state[i] == 0) continue;
      const double target = state[i] == 1 ? lower(i) : upper(i);
      if (std::isinf(target)) meaningful = false;
      targets(static_cast<Eigen::Index>(active.size())) = target;
      active.push_back(i);
    }
    const Eigen::Index k = static_cast<Eigen::Index>(active.size());
    if (meaningful && k <= n) {
      Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k, n + k);
      Eigen::VectorXd rhs(n + k);
      kkt.topLeftCorner(n, n) = problem.hessian;
      rhs.head(n) = -problem.gradient;
      for (Eigen::Index j = 0; j < k; ++j) {
        kkt.block(n + j, 0, 1, n) = rows.row(active[j]);
        kkt.block(0, n + j, n, 1) = rows.row(active[j]).transpose();
        rhs(n + j) = targets(j);
      }
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
      if (lu.isInvertible()) {
        const Eigen::VectorXd x = lu.solve(rhs).head(n);
        if (feasible(x) && objective(problem, x) < best_value) {
          best_value = objective(problem, x);
          best_x = x;
        }
      }
    }
    Eigen::Index digit = 0;
    while (digit < count && state[digit] == 2) state[digit++] = 0;
    if (digit == count) break;
    ++state[digit];
  }
  return best_value < kInf;
}

// A condensed MPC problem for a first-order plant y+ = a y + b u over a horizon of 10
// inputs: track a step reference with input limits |u| <= 1 and rate limits
// |u_k - u_{k-1}| <= rate (from the previously applied input) as rows of G.
QpProblem mpc_problem(double reference, double previous_input, double rate) {
  const Eigen::Index horizon = 10;
  const double a = 0.9, b = 0.5, y0 = 0.0, input_weight = 0.01, rate_weight = 0.1;
  // Output k + 1 depends on inputs 0..k: y_{k+1} = a^{k+1} y0 + sum_j a^{k-j} b u_j.
  Eigen::MatrixXd response = Eigen::MatrixXd::Zero(horizon, horizon);
  Eigen::VectorXd free_response(horizon);
  for (Eigen::Index k = 0; k < horizon; ++k) {
    free_response(k) = std::pow(a, k + 1) * y0;
    for (Eigen::Index j = 0; j <= k; ++j) response(k, j) = std::pow(a, k - j) * b;
  }
  // Differences u_k - u_{k-1}, with u_{-1} the previous input moved to the offset.
  Eigen::MatrixXd difference = Eigen::MatrixXd::Identity(horizon, horizon);
  for (Eigen::Index k = 1; k < horizon; ++k) difference(k, k - 1) = -1.0;
  Eigen::VectorXd difference_offset = Eigen::VectorXd::Zero(horizon);
  difference_offset(0) = -previous_input;

  QpProblem problem;
  problem.hessian = response.transpose() * response +
                    input_weight * Eigen::MatrixXd::Identity(horizon, horizon) +
                    rate_weight * difference.transpose() * difference;
  problem.gradient =
      response.transpose() * (free_response - Eigen::VectorXd::Constant(horizon, reference)) +
      rate_weight * difference.transpose() * difference_offset;
  problem.constraints = difference;
  problem.lower = Eigen::VectorXd::Constant(horizon, -rate) - difference_offset;
  problem.upper = Eigen::VectorXd::Constant(horizon, rate) - difference_offset;
  problem.variable_lower = Eigen::VectorXd::Constant(horizon, -1.0);
  problem.variable_upper = Eigen::VectorXd::Constant(horizon, 1.0);
  return problem;
}

QpProblem small_problem() {
  QpProblem problem;
  problem.hessian = Eigen::Matrix2d{{2.0, 0.5}, {0.5, 1.0}};
  problem.gradient = Eigen::Vector2d{1.0, -1.0};
  problem.constraints = Eigen::RowVector2d{1.0, 1.0};
  problem.lower = Eigen::VectorXd::Constant(1, -1.0);
  problem.upper = Eigen::VectorXd::Constant(1, 1.0);
  problem.variable_lower = Eigen::Vector2d{-2.0, -2.0};
  problem.variable_upper = Eigen::Vector2d{2.0, 2.0};
  return problem;
}

void expect_rejected(const std::function<void(QpProblem&, QpSettings&)>& corrupt,
                     const std::vector<std::string>& expected_fragments) {
  QpProblem problem = small_problem();
  QpSettings settings;
  corrupt(problem, settings);
  try {
    solve_qp(problem, settings);
    ADD_FAILURE() << "no exception; expected one mentioning " << expected_fragments.front();
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    for (const std::string& fragment : expected_fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message \"" << message << "\" lacks \"" << fragment << "\"";
    }
  }
}

}  // namespace

TEST(QpSolver, UnconstrainedMinimizerIsMinusHInverseG) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Index n = 1 + trial % 8;
    QpProblem problem;
    problem.hessian = random_positive_definite(rng, n);
    problem.gradient = random_vector(rng, n, 2.0);
    const Eigen::VectorXd expected = problem.hessian.fullPivLu().solve(-problem.gradient);
    const QpResult result = solve_qp(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved);
    EXPECT_LT((result.x - expected).lpNorm<Eigen::Infinity>(), 1e-10 * (1 + expected.norm()));
    EXPECT_EQ(result.iterations, 0);
    EXPECT_EQ(result.constraint_multipliers.size(), 0);
    EXPECT_TRUE(result.variable_multipliers.isZero(0.0));

    // Rows with both bounds infinite constrain nothing.
    problem.constraints = random_matrix(rng, 3, n);
    problem.lower = Eigen::VectorXd::Constant(3, -kInf);
    problem.upper = Eigen::VectorXd::Constant(3, kInf);
    const QpResult free_rows = solve_qp(problem);
    EXPECT_LT((free_rows.x - expected).lpNorm<Eigen::Infinity>(), 1e-10 * (1 + expected.norm()));
    EXPECT_TRUE(free_rows.constraint_multipliers.isZero(0.0));
  }
}

TEST(QpSolver, RandomProblemsSatisfyKktConditions) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> variables(1, 6), rows(0, 8);
  KktResidual worst;
  for (int trial = 0; trial < 400; ++trial) {
    const QpProblem problem =
        random_feasible_problem(rng, variables(rng), rows(rng), trial % 2 == 0);
    const QpResult result = solve_qp(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved) << "trial " << trial;
    const KktResidual residual = kkt_residual(problem, result);
    EXPECT_LT(residual.stationarity, 1e-8) << "trial " << trial;
    EXPECT_LT(residual.primal_infeasibility, 1e-8) << "trial " << trial;
    EXPECT_EQ(residual.dual_infeasibility, 0.0) << "trial " << trial;
    EXPECT_LT(residual.complementarity, 1e-8) << "trial " << trial;
    worst.stationarity = std::max(worst.stationarity, residual.stationarity);
    worst.primal_infeasibility =
        std::max(worst.primal_infeasibility, residual.primal_infeasibility);
    worst.complementarity = std::max(worst.complementarity, residual.complementarity);
  }
  RecordProperty("max_stationarity", scientific(worst.stationarity));
  RecordProperty("max_primal_infeasibility", scientific(worst.primal_infeasibility));
  RecordProperty("max_complementarity", scientific(worst.complementarity));
}

TEST(QpSolver, MatchesBruteForceEnumerationOfActiveSets) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> variables(1, 3), rows(0, 5);
  int with_active_constraints = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Index n = variables(rng);
    // Boxes count towards the enumeration, so only give them to problems with few rows.
    const Eigen::Index m = rows(rng);
    const QpProblem problem = random_feasible_problem(rng, n, m, m <= 3 && trial % 2 == 0);
    Eigen::VectorXd best_x;
    double best_value = 0.0;
    ASSERT_TRUE(brute_force_optimum(problem, best_x, best_value)) << "trial " << trial;
    const QpResult result = solve_qp(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved) << "trial " << trial;
    EXPECT_NEAR(objective(problem, result.x), best_value, 1e-8 * (1 + std::abs(best_value)))
        << "trial " << trial;
    EXPECT_LT((result.x - best_x).lpNorm<Eigen::Infinity>(), 1e-7) << "trial " << trial;
    if (!result.constraint_multipliers.isZero(0.0) || !result.variable_multipliers.isZero(0.0)) {
      ++with_active_constraints;
    }
  }
  // The comparison is only worth something if constraints actually bind.
  EXPECT_GT(with_active_constraints, 200);
}

TEST(QpSolver, AgreesWithBruteForceOnWhetherAProblemIsFeasible) {
  // Bounds around independent random values: some problems are feasible, some are not.
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> variables(1, 3), rows(1, 5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Index n = variables(rng), m = rows(rng);
    QpProblem problem;
    problem.hessian = random_positive_definite(rng, n);
    problem.gradient = random_vector(rng, n, 3.0);
    problem.constraints = random_matrix(rng, m, n);
    problem.lower.resize(m);
    problem.upper.resize(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      random_bounds(rng, 3.0 * (unit(rng) - 0.5), problem.lower(i), problem.upper(i));
    }
    Eigen::VectorXd best_x;
    double best_value = 0.0;
    const bool feasible = brute_force_optimum(problem, best_x, best_value);
    const QpResult result = solve_qp(problem);
    ASSERT_TRUE(result.x.allFinite()) << "trial " << trial;
    if (feasible) {
      ASSERT_EQ(result.status, QpStatus::kSolved) << "trial " << trial;
      EXPECT_LT((result.x - best_x).lpNorm<Eigen::Infinity>(), 1e-7) << "trial " << trial;
    } else {
      EXPECT_EQ(result.status, QpStatus::kInfeasible) << "trial " << trial;
      ++infeasible;
    }
  }
  EXPECT_GT(infeasible, 30);
  EXPECT_LT(infeasible, 270);
}

TEST(QpSolver, ReportsInfeasibleProblems) {
  QpProblem problem;
  problem.hessian = Eigen::Matrix2d::Identity();
  problem.gradient = Eigen::Vector2d::Zero();
  problem.variable_upper = Eigen::Vector2d{1.0, 1.0};

  // x1 + x2 >= 3 cannot hold with x <= 1.
  problem.constraints = Eigen::RowVector2d{1.0, 1.0};
  problem.lower = Eigen::VectorXd::Constant(1, 3.0);
  problem.upper = Eigen::VectorXd::Constant(1, kInf);
  QpResult result = solve_qp(problem);
  EXPECT_EQ(result.status, QpStatus::kInfeasible);
  EXPECT_TRUE(result.x.allFinite());

  // At exactly 2 the feasible set shrinks to the single point (1, 1), which must be found.
  problem.lower(0) = 2.0;
  result = solve_qp(problem);
  ASSERT_EQ(result.status, QpStatus::kSolved);
  EXPECT_LT((result.x - Eigen::Vector2d{1.0, 1.0}).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT(largest(kkt_residual(problem, result)), 1e-12);

  // Inconsistent equalities: x1 + x2 = 1 and 2 x1 + 2 x2 = 3.
  problem.variable_upper.resize(0);
  problem.constraints = Eigen::Matrix2d{{1.0, 1.0}, {2.0, 2.0}};
  problem.lower = problem.upper = Eigen::Vector2d{1.0, 3.0};
  EXPECT_EQ(solve_qp(problem).status, QpStatus::kInfeasible);

  // Consistent but redundant equalities are fine: x1 + x2 = 1 twice over.
  problem.lower = problem.upper = Eigen::Vector2d{1.0, 2.0};
  result = solve_qp(problem);
  ASSERT_EQ(result.status, QpStatus::kSolved);
  EXPECT_LT((result.x - Eigen::Vector2d{0.5, 0.5}).lpNorm<Eigen::Infinity>(), 1e-12);

  // Two rows with disjoint ranges for the same direction: a' x >= 1 and -a' x >= 1.
  problem.constraints = Eigen::Matrix2d{{1.0, -2.0}, {-1.0, 2.0}};
  problem.lower = Eigen::Vector2d{1.0, 1.0};
  problem.upper = Eigen::Vector2d{kInf, kInf};
  EXPECT_EQ(solve_qp(problem).status, QpStatus::kInfeasible);

  // A zero row with a bound it cannot meet.
  problem.constraints = Eigen::RowVector2d::Zero();
  problem.lower = Eigen::VectorXd::Constant(1, 0.5);
  problem.upper = Eigen::VectorXd::Constant(1, kInf);
  EXPECT_EQ(solve_qp(problem).status, QpStatus::kInfeasible);
}

TEST(QpSolver, EqualityConstraintsMatchTheKktSystem) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Index n = 2 + trial % 5;
    const Eigen::Index m = 1 + trial % n;  // 1..n rows, independent almost surely
    QpProblem problem;
    problem.hessian = random_positive_definite(rng, n);
    problem.gradient = random_vector(rng, n, 2.0);
    problem.constraints = random_matrix(rng, m, n);
    problem.lower = problem.upper = random_vector(rng, m, 1.0);
    // Stationarity H x + g + A' y = 0 and A x = b, solved directly.
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + m, n + m);
    kkt.topLeftCorner(n, n) = problem.hessian;
    kkt.topRightCorner(n, m) = problem.constraints.transpose();
    kkt.bottomLeftCorner(m, n) = problem.constraints;
    Eigen::VectorXd rhs(n + m);
    rhs << -problem.gradient, problem.lower;
    const Eigen::VectorXd solution = kkt.fullPivLu().solve(rhs);
    const QpResult result = solve_qp(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved);
    EXPECT_LT((result.x - solution.head(n)).lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_LT((result.constraint_multipliers - solution.tail(m)).lpNorm<Eigen::Infinity>(),
              1e-8 * (1 + solution.tail(m).norm()));
    EXPECT_LT((problem.constraints * result.x - problem.lower).lpNorm<Eigen::Infinity>(), 1e-12);
  }
}

TEST(QpSolver, BoxConstraintsWithDiagonalHessianClamp) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> positive(0.1, 10.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Index n = 1 + trial % 10;
    Eigen::VectorXd diagonal(n);
    for (Eigen::Index j = 0; j < n; ++j) diagonal(j) = positive(rng);
    QpProblem problem;
    problem.hessian = diagonal.asDiagonal();
    problem.gradient = random_vector(rng, n, 5.0);
    problem.variable_lower = random_vector(rng, n, 0.5) - Eigen::VectorXd::Constant(n, 0.6);
    problem.variable_upper = problem.variable_lower + random_vector(rng, n, 1.0).cwiseAbs();
    if (n > 2) problem.variable_upper(1) = problem.variable_lower(1);  // a fixed variable
    if (n > 3) problem.variable_lower(2) = -kInf;
    // Separable: each coordinate minimizes h_j x^2 / 2 + g_j x over an interval.
    const Eigen::VectorXd unconstrained = -problem.gradient.cwiseQuotient(diagonal);
    const Eigen::VectorXd expected =
        unconstrained.cwiseMax(problem.variable_lower).cwiseMin(problem.variable_upper);
    const QpResult result = solve_qp(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved);
    EXPECT_LT((result.x - expected).lpNorm<Eigen::Infinity>(), 1e-12);
    // The bound's multiplier balances the gradient: w = -(H x + g).
    const Eigen::VectorXd multipliers = -(diagonal.cwiseProduct(expected) + problem.gradient);
    EXPECT_LT((result.variable_multipliers - multipliers).lpNorm<Eigen::Infinity>(), 1e-10);
  }
}

TEST(QpSolver, DegenerateVertexWithDependentConstraints) {
  // Minimize |x - (-1, -1)|^2 over x1 >= 1 (twice, as a row and as a bound),
  // x1 + x2 >= 2 and x2 >= 1: four constraints pass through the solution (1, 1).
  QpProblem problem;
  problem.hessian = Eigen::Matrix2d::Identity();
  problem.gradient = Eigen::Vector2d{1.0, 1.0};
  problem.constraints = Eigen::Matrix2d{{1.0, 0.0}, {1.0, 1.0}};
  problem.lower = Eigen::Vector2d{1.0, 2.0};
  problem.upper = Eigen::Vector2d{kInf, kInf};
  problem.variable_lower = Eigen::Vector2d{1.0, 1.0};
  const QpResult result = solve_qp(problem);
  ASSERT_EQ(result.status, QpStatus::kSolved);
  EXPECT_LT((result.x - Eigen::Vector2d{1.0, 1.0}).lpNorm<Eigen::Infinity>(), 1e-12);
  const KktResidual residual = kkt_residual(problem, result);
  EXPECT_LT(largest(residual), 1e-12);
}

TEST(QpSolver, RedundantConstraintsAreNotMistakenForInfeasibility) {
  // Twice as many equalities as variables, all through one point, plus tight inequalities
  // and rescaled duplicates, with a nearly singular hessian so that the unconstrained
  // minimizer (and with it the rounding in x) is huge. The problem is feasible, with the
  // point as its only feasible x.
  std::mt19937 rng(41);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Index n = 2 + trial % 7, m = 4 * n;
    QpProblem problem;
    const Eigen::MatrixXd factor = random_matrix(rng, n, n - 1);
    problem.hessian = factor * factor.transpose() + 1e-9 * Eigen::MatrixXd::Identity(n, n);
    problem.gradient = random_vector(rng, n, 3.0);
    problem.constraints = random_matrix(rng, m, n);
    for (Eigen::Index i = 3 * n; i < m; ++i) {
      problem.constraints.row(i) = (i % 2 == 0 ? 2.0 : -1.0) * problem.constraints.row(i - n);
    }
    const Eigen::VectorXd point = random_vector(rng, n, 1.0);
    problem.lower = problem.constraints * point;
    problem.upper = problem.lower;
    for (Eigen::Index i = 2 * n; i < m; ++i) problem.upper(i) = kInf;  // tight inequalities
    const QpResult result = solve_qp(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved) << "trial " << trial;
    EXPECT_LT((result.x - point).lpNorm<Eigen::Infinity>(), 1e-9) << "trial " << trial;
  }
}

TEST(QpSolver, CondensedMpcProblemWithRateLimits) {
  const double rate = 0.15;
  const QpProblem problem = mpc_problem(3.0, -0.2, rate);
  const QpResult result = solve_qp(problem);
  ASSERT_EQ(result.status, QpStatus::kSolved);
  const KktResidual residual = kkt_residual(problem, result);
  EXPECT_LT(largest(residual), 1e-10);
  // The reference is out of reach: the inputs ramp up at the rate limit from the previous
  // input and then saturate, so both kinds of constraint bind.
  int active_rates = 0, active_limits = 0;
  for (Eigen::Index k = 0; k < 10; ++k) {
    if (result.constraint_multipliers(k) > 1e-9) ++active_rates;
    if (result.variable_multipliers(k) > 1e-9) ++active_limits;
  }
  EXPECT_GT(active_rates, 0);
  EXPECT_GT(active_limits, 0);
  EXPECT_NEAR(result.x(0), -0.2 + rate, 1e-12);
  const QpResult cold = result;

  // Warm started from its own active set the solve reaches the same point with no drops.
  QpSettings settings;
  settings.warm_start = QpWarmStart{cold.constraint_multipliers, cold.variable_multipliers};
  const QpResult warm = solve_qp(problem, settings);
  ASSERT_EQ(warm.status, QpStatus::kSolved);
  EXPECT_LT((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ(warm.iterations, active_rates + active_limits);
  EXPECT_LE(warm.iterations, cold.iterations);
}

TEST(QpSolver, WarmStartDoesNotChangeTheSolution) {
  // The warm start only orders the additions, so any guess, right or wrong, must give the
  // cold solution; on a problem shifted by one sample the previous active set is a good one.
  std::mt19937 rng(17);
  int warm_total = 0, cold_total = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const QpProblem previous =
        mpc_problem(3.0 * std::sin(0.3 * trial), 0.8 * std::cos(0.2 * trial), 0.2);
    const QpProblem current =
        mpc_problem(3.0 * std::sin(0.3 * trial + 0.05), 0.8 * std::cos(0.2 * trial + 0.02), 0.2);
    const QpResult previous_result = solve_qp(previous);
    QpSettings settings;
    settings.warm_start =
        QpWarmStart{previous_result.constraint_multipliers, previous_result.variable_multipliers};
    const QpResult warm = solve_qp(current, settings);
    const QpResult cold = solve_qp(current);
    ASSERT_EQ(warm.status, QpStatus::kSolved);
    ASSERT_EQ(cold.status, QpStatus::kSolved);
    EXPECT_LT((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-10) << "trial " << trial;
    EXPECT_LT(largest(kkt_residual(current, warm)), 1e-9) << "trial " << trial;
    warm_total += warm.iterations;
    cold_total += cold.iterations;

    // A random (mostly wrong) guess on a random problem.
    const QpProblem random = random_feasible_problem(rng, 4, 6, true);
    settings.warm_start = QpWarmStart{random_vector(rng, 6, 1.0), random_vector(rng, 4, 1.0)};
    const QpResult guessed = solve_qp(random, settings);
    ASSERT_EQ(guessed.status, QpStatus::kSolved);
    EXPECT_LT((guessed.x - solve_qp(random).x).lpNorm<Eigen::Infinity>(), 1e-9)
        << "trial " << trial;
  }
  EXPECT_LE(warm_total, cold_total);
}

TEST(QpSolver, StopsAtTheIterationLimit) {
  const QpProblem problem = mpc_problem(3.0, -0.2, 0.15);
  QpSettings settings;
  settings.max_iterations = 1;
  const QpResult result = solve_qp(problem, settings);
  EXPECT_EQ(result.status, QpStatus::kMaxIterations);
  EXPECT_EQ(result.iterations, 1);
  EXPECT_TRUE(result.x.allFinite());
}

TEST(QpSolver, KktResidualMeasuresEachCondition) {
  // minimize x^2 / 2 - 2 x subject to x <= 1: x = 1 with upper multiplier 1.
  QpProblem problem;
  problem.hessian = Eigen::MatrixXd::Identity(1, 1);
  problem.gradient = Eigen::VectorXd::Constant(1, -2.0);
  problem.constraints = Eigen::MatrixXd::Ones(1, 1);
  problem.lower = Eigen::VectorXd::Constant(1, -kInf);
  problem.upper = Eigen::VectorXd::Constant(1, 1.0);
  QpResult candidate;
  candidate.x = Eigen::VectorXd::Constant(1, 1.0);
  candidate.constraint_multipliers = Eigen::VectorXd::Constant(1, 1.0);
  candidate.variable_multipliers = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(largest(kkt_residual(problem, candidate)), 0.0);

  const QpResult solved = solve_qp(problem);
  EXPECT_NEAR(solved.x(0), 1.0, 1e-15);
  EXPECT_NEAR(solved.constraint_multipliers(0), 1.0, 1e-15);

  candidate.x(0) = 1.5;  // infeasible by 0.5, 1.5 - 2 + 1 off stationarity, 1 * 0.5 slack
  KktResidual residual = kkt_residual(problem, candidate);
  EXPECT_DOUBLE_EQ(residual.primal_infeasibility, 0.5);
  EXPECT_DOUBLE_EQ(residual.stationarity, 0.5);
  EXPECT_DOUBLE_EQ(residual.complementarity, 0.5);
  EXPECT_EQ(residual.dual_infeasibility, 0.0);

  candidate.x(0) = 1.0;  // a lower-side multiplier on a row without a lower bound
  candidate.constraint_multipliers(0) = -1.0;
  residual = kkt_residual(problem, candidate);
  EXPECT_DOUBLE_EQ(residual.dual_infeasibility, 1.0);
  EXPECT_DOUBLE_EQ(residual.stationarity, 2.0);

  candidate.x.resize(2);
  EXPECT_THROW(kkt_residual(problem, candidate), std::invalid_argument);
}

TEST(QpSolver, RejectsInvalidInputNamingTheField) {
  using Fragments = std::vector<std::string>;
  expect_rejected([](QpProblem& p, QpSettings&) { p.hessian = Eigen::MatrixXd::Ones(2, 3); },
                  Fragments{"QpProblem.hessian", "2 x 3", "square"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.hessian.resize(0, 0); },
                  Fragments{"QpProblem.hessian", "non-empty"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.gradient = Eigen::Vector3d::Zero(); },
                  Fragments{"QpProblem.gradient", "3 entries", "expected 2"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.constraints = Eigen::RowVector3d::Ones(); },
                  Fragments{"QpProblem.constraints", "1 x 3", "2 columns"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.lower = Eigen::Vector2d::Zero(); },
                  Fragments{"QpProblem.lower", "2 entries", "expected 1"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.upper.resize(0); },
                  Fragments{"QpProblem.upper", "0 entries", "expected 1"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.variable_lower = Eigen::Vector3d::Zero(); },
                  Fragments{"QpProblem.variable_lower", "3 entries"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.variable_upper = Eigen::VectorXd::Ones(1); },
                  Fragments{"QpProblem.variable_upper", "1 entries"});
  expect_rejected(
      [](QpProblem& p, QpSettings&) { p.lower(0) = 1.5; },
      Fragments{"QpProblem.lower(0) = 1.5", "QpProblem.upper(0) = 1", "lower <= upper"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.variable_lower(1) = 3.0; },
                  Fragments{"QpProblem.variable_lower(1)", "QpProblem.variable_upper(1)"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.gradient(1) = std::nan(""); },
                  Fragments{"QpProblem.gradient(1) = nan", "finite"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.constraints(0, 1) = kInf; },
                  Fragments{"QpProblem.constraints(0, 1)", "finite"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.hessian(1, 1) = kInf; },
                  Fragments{"QpProblem.hessian(1, 1)", "finite"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.lower(0) = kInf; },
                  Fragments{"QpProblem.lower(0) = inf", "-inf"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.upper(0) = std::nan(""); },
                  Fragments{"QpProblem.upper(0) = nan", "+inf"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.variable_upper(0) = -kInf; },
                  Fragments{"QpProblem.variable_upper(0) = -inf"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.hessian(0, 1) = 0.7; },
                  Fragments{"QpProblem.hessian", "symmetric"});
  expect_rejected(
      [](QpProblem& p, QpSettings&) {
        p.hessian = Eigen::Matrix2d{{1, 2}, {2, 1}};
      },
      Fragments{"QpProblem.hessian", "positive definite"});
  expect_rejected(
      [](QpProblem& p, QpSettings&) {
        p.hessian = Eigen::Matrix2d{{1, 1}, {1, 1}};
      },
      Fragments{"QpProblem.hessian", "positive definite"});
  expect_rejected([](QpProblem& p, QpSettings&) { p.hessian.setZero(); },
                  Fragments{"QpProblem.hessian", "positive definite"});
  expect_rejected([](QpProblem&, QpSettings& s) { s.tolerance = 0.0; },
                  Fragments{"QpSettings.tolerance"});
  expect_rejected([](QpProblem&, QpSettings& s) { s.tolerance = std::nan(""); },
                  Fragments{"QpSettings.tolerance"});
  expect_rejected([](QpProblem&, QpSettings& s) { s.max_iterations = 0; },
                  Fragments{"QpSettings.max_iterations"});
  expect_rejected(
      [](QpProblem&, QpSettings& s) {
        s.warm_start = QpWarmStart{Eigen::Vector3d::Zero(), Eigen::VectorXd()};
      },
      Fragments{"QpSettings.warm_start.constraint_multipliers", "3 entries"});
  expect_rejected(
      [](QpProblem&, QpSettings& s) {
        s.warm_start = QpWarmStart{Eigen::VectorXd(), Eigen::VectorXd::Zero(1)};
      },
      Fragments{"QpSettings.warm_start.variable_multipliers", "1 entries"});

  // The unchanged problem is valid, so the cases above fail for the stated reason alone.
  EXPECT_EQ(solve_qp(small_problem()).status, QpStatus::kSolved);
}
