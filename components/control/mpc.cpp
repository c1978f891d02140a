#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>

#include "framework/core/model.hpp"
#include "framework/core/registry.hpp"
#include "framework/io/state_space_file.hpp"
#include "framework/numerics/qp.hpp"
#include "framework/numerics/state_space.hpp"

namespace hpsim {

// Model-predictive controller; equations in kDescription (hpsim describe control.mpc).
// The command starts inside [u_min, u_max] so that holding it (du = 0) is always feasible
// for the limits. The hessian does not change from hit to hit: it is factored once, in the
// constructor, and each hit's QP starts from the previous hit's active set (kept as modes,
// so a rerun repeats the same iterations).
class Mpc final : public ComponentBase<Mpc> {
 public:
  static constexpr const char* kDescription =
      "Model-predictive controller (paper Eqs. 53-57) on a discrete state-space model file\n"
      "(from hpsim identify or hpsim linearize --discrete).\n"
      "  min sum_{i=1..P} q (y(k+i) - R)^2 + sum_{l<M} r du_l^2,  u_min <= u <= u_max,\n"
      "  |du| <= du_max,  F_min |v| <= sgn(v) F <= F_max |v| (optional force band, Eq. 55);\n"
      "  u is held after the M moves, v at its measurement over the horizon;\n"
      "  u(k) = u(k-1) + du_0 is applied and held until the next hit\n"
      "  innovations-form estimator x(k+1) = A x + B u + K (y - C x - D u)\n"
      "A hit whose force band leaves no feasible move drops the band (counted: band_relaxed);\n"
      "a hit whose QP fails holds the last command (counted: failed_solves). The command\n"
      "starts at 0 clamped into [u_min, u_max].";

  explicit Mpc(Builder& b) {
    period_ = b.sampled("sample period");
    const std::string plant_file =
        b.file_path("plant", "discrete state-space model file (relative to this netlist)");
    const auto horizon = b.integer("prediction_horizon", 20, Bounds::closed(1, 500),
                                   "prediction horizon P [samples]");
    const auto moves = b.integer("control_horizon", 5, Bounds::closed(1, 100),
                                 "control horizon M [samples], at most P");
    b.require(moves <= horizon, "control_horizon", "must not exceed prediction_horizon");
    output_weight_ = b.real("q", "1", 1.0, Bounds::positive(), "output error weight q");
    move_weight_ = b.real("r", "1", 0.01, Bounds::positive(), "move weight r");
    u_min_ = b.real("u_min", "1", -1.0, Bounds::any(), "lower command limit (Eq. 56)");
    u_max_ = b.real("u_max", "1", 1.0, Bounds::any(), "upper command limit (Eq. 56)");
    b.require(u_min_ < u_max_, "u_max", "must be above 'u_min'");
    du_max_ = b.real("du_max", "1", kInfinity, Bounds::positive(), "largest move per sample");
    setpoint_value_ =
        b.real("setpoint", "1", 0.0, Bounds::any(), "reference R when input 'sp' is unconnected");
    const auto output =
        b.integer("output", 1, Bounds::at_least(1), "plant output that is controlled (1-based)");
    const auto force_output = b.integer("force_output", 0, Bounds::at_least(0),
                                        "plant output that is the damper force (0: no band)");
    force_min_ = b.real("force_min", "N*s/m", 0.0, Bounds::non_negative(),
                        "F_min of the force band (Eq. 55)");
    force_max_ = b.real("force_max", "N*s/m", kInfinity, Bounds::positive(),
                        "F_max of the force band (Eq. 55)");
    const auto max_iterations =
        b.integer("max_iterations", 1000, Bounds::at_least(1),
                  "QP iterations per hit at most; a hit that needs more holds the command");
    warm_start_ = b.boolean("warm_start", true, "start each QP from the last hit's active set");
    measurement_ = b.signal_input("y", "measured output y(k)");
    setpoint_ = b.signal_input("sp", "reference R (optional)", true);
    deflection_rate_ = b.signal_input("v", "suspension deflection rate for the force band", true);
    command_ = b.signal_output("u", "command u(k), held between hits");
    held_ = b.mode("u", std::min(std::max(0.0, u_min_), u_max_), "command u(k)");
    relaxed_count_ =
        b.incident_counter("band_relaxed", "hits at which the force band (Eq. 55) was dropped");
    failed_count_ = b.incident_counter(
        "failed_solves", "hits at which the QP found no solution and the last command was held");
    iteration_count_ = b.mode("qp_iterations", 0.0, "QP iterations over all hits");
    predicted_ = b.observable("predicted", "1", "the model's y(k) given the past");
    relaxed_observable_ = b.observable("band_relaxed", "1", "hits with the force band dropped");
    failed_observable_ =
        b.observable("failed_solves", "1", "hits whose QP failed (the command was held)");
    iterations_observable_ =
        b.observable("qp_iterations", "1", "QP iterations (active-set changes) over all hits");
    settings_.max_iterations = static_cast<int>(max_iterations);
    if (b.describing()) return;

    StateSpaceModel plant;
    try {
      plant = read_state_space(plant_file);
    } catch (const ModelError& error) {
      b.require(false, "plant", error.what());
    }
    b.require(plant.discrete, "plant", "must be a discrete model (kind: discrete)");
    b.require(std::fabs(plant.sample_time - period_) <= 1e-9 * period_, "period",
              fmt::format("must equal the plant model's sample_time ({:g} s)", plant.sample_time));
    b.require(plant.num_inputs() == 1, "plant",
              fmt::format("must have one input (the command), has {}", plant.num_inputs()));
    b.require(output <= plant.num_outputs(), "output",
              fmt::format("the plant has {} outputs", plant.num_outputs()));
    b.require(force_output <= plant.num_outputs(), "force_output",
              fmt::format("the plant has {} outputs", plant.num_outputs()));
    const int n = plant.num_states();
    const auto measured = static_cast<Eigen::Index>(output - 1);
    a_ = plant.A;
    b_ = plant.B.col(0);
    c_ = plant.C.row(measured);
    d_ = plant.D(measured, 0);
    k_ = plant.K.size() > 0 ? Eigen::VectorXd(plant.K.col(measured)) : Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i)
      state_.push_back(b.mode(fmt::format("x{}", i + 1), 0.0, "estimated plant state"));
    predictions_ = Prediction(plant, measured, static_cast<int>(horizon), static_cast<int>(moves));
    if (force_output > 0) {
      band_ = Prediction(plant, static_cast<Eigen::Index>(force_output - 1),
                         static_cast<int>(horizon), static_cast<int>(moves));
    }
    const Eigen::MatrixXd& theta = predictions_.moves;
    hessian_.emplace(2.0 * (output_weight_ * theta.transpose() * theta +
                            move_weight_ * Eigen::MatrixXd::Identity(moves, moves)));
    // u(k+j) = u(k-1) + sum_{l <= j} du_l: lower-triangular ones.
    cumulative_ = Eigen::MatrixXd::Zero(moves, moves);
    cumulative_.triangularView<Eigen::Lower>().setOnes();
    // The active set, by the signs of its multipliers: per move, then per constraint row
    // (the command limits, then the force band's rows).
    const Eigen::Index band_rows = band_.moves.rows();
    for (Eigen::Index l = 0; l < moves; ++l)
      active_moves_.push_back(b.mode(fmt::format("active_move{}", l + 1), 0.0, "warm start"));
    for (Eigen::Index r = 0; r < moves + band_rows; ++r)
      active_rows_.push_back(b.mode(fmt::format("active_row{}", r + 1), 0.0, "warm start"));
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(command_, S(x.mode(held_)));
    x.observe(relaxed_observable_, S(x.mode(relaxed_count_)));
    x.observe(failed_observable_, S(x.mode(failed_count_)));
    x.observe(iterations_observable_, S(x.mode(iteration_count_)));
    if (x.observing()) {
      double prediction = d_ * x.mode(held_);
      for (std::size_t i = 0; i < state_.size(); ++i)
        prediction += c_(static_cast<Eigen::Index>(i)) * x.mode(state_[i]);
      x.observe(predicted_, S(prediction));
    }
  }

  void on_sample(const LocalState& x, Modes& modes) const override {
    const Eigen::Index n = a_.rows();
    Eigen::VectorXd estimate(n);
    for (Eigen::Index i = 0; i < n; ++i) estimate(i) = modes[state_[i]];
    const double previous = modes[held_];
    const double innovation = x.signal(measurement_) - c_.dot(estimate) - d_ * previous;
    const Eigen::VectorXd start = a_ * estimate + k_ * innovation;
    const double reference = x.connected(setpoint_) ? x.signal(setpoint_) : setpoint_value_;

    const Eigen::VectorXd free = predictions_.free(start, previous);
    QpProblem problem;
    problem.gradient = 2.0 * output_weight_ * predictions_.moves.transpose() *
                       (free - Eigen::VectorXd::Constant(free.size(), reference));
    const Eigen::Index moves = hessian_->matrix().rows();
    problem.variable_lower = Eigen::VectorXd::Constant(moves, -du_max_);
    problem.variable_upper = Eigen::VectorXd::Constant(moves, du_max_);
    const bool banded = band_.moves.size() > 0 && x.connected(deflection_rate_);
    const Eigen::Index horizon = banded ? band_.moves.rows() : 0;
    problem.constraints.resize(moves + horizon, moves);
    problem.lower.resize(moves + horizon);
    problem.upper.resize(moves + horizon);
    problem.constraints.topRows(moves) = cumulative_;
    problem.lower.head(moves).setConstant(u_min_ - previous);
    problem.upper.head(moves).setConstant(u_max_ - previous);
    if (banded) {
      const double rate = x.signal(deflection_rate_);
      const double sign = rate >= 0.0 ? 1.0 : -1.0;
      const Eigen::VectorXd force = sign * band_.free(start, previous);
      problem.constraints.bottomRows(horizon) = sign * band_.moves;
      problem.lower.tail(horizon) =
          Eigen::VectorXd::Constant(horizon, force_min_ * std::fabs(rate)) - force;
      problem.upper.tail(horizon) =
          Eigen::VectorXd::Constant(horizon, force_max_ * std::fabs(rate)) - force;
    }
    QpResult result = solve(problem, modes);
    if (result.status != QpStatus::kSolved && banded) {
      problem.constraints.conservativeResize(moves, moves);
      problem.lower.conservativeResize(moves);
      problem.upper.conservativeResize(moves);
      result = solve(problem, modes);
      modes.increment(relaxed_count_);
    }
    const bool solved = result.status == QpStatus::kSolved;
    if (!solved) modes.increment(failed_count_);
    remember_active_set(solved ? &result : nullptr, modes);
    // Holding the last command is the fallback of a failed solve. The clamp also removes
    // the QP's tolerance (1e-9) from a command on a limit.
    const double move = solved ? result.x(0) : 0.0;
    const double command = std::min(std::max(previous + move, u_min_), u_max_);
    const Eigen::VectorXd next = start + b_ * command;
    for (Eigen::Index i = 0; i < n; ++i) modes.set(state_[i], next(i));
    modes.set(held_, command);
  }

 private:
  // The QP with the factored hessian, warm started from the active set in `modes`.
  QpResult solve(const QpProblem& problem, Modes& modes) const {
    QpSettings settings = settings_;
    if (warm_start_) {
      QpWarmStart guess;
      guess.variable_multipliers.resize(static_cast<Eigen::Index>(active_moves_.size()));
      for (std::size_t l = 0; l < active_moves_.size(); ++l)
        guess.variable_multipliers(static_cast<Eigen::Index>(l)) = modes[active_moves_[l]];
      guess.constraint_multipliers.resize(problem.constraints.rows());
      for (Eigen::Index r = 0; r < problem.constraints.rows(); ++r)
        guess.constraint_multipliers(r) = modes[active_rows_[static_cast<std::size_t>(r)]];
      settings.warm_start = std::move(guess);
    }
    QpResult result = solve_qp(problem, *hessian_, settings);
    modes.set(iteration_count_, modes[iteration_count_] + result.iterations);
    return result;
  }

  // The signs of the solution's multipliers, or no guess after a failed solve.
  void remember_active_set(const QpResult* result, Modes& modes) const {
    auto sign = [](double value) { return value > 0.0 ? 1.0 : (value < 0.0 ? -1.0 : 0.0); };
    for (std::size_t l = 0; l < active_moves_.size(); ++l) {
      const auto index = static_cast<Eigen::Index>(l);
      modes.set(active_moves_[l], result ? sign(result->variable_multipliers(index)) : 0.0);
    }
    for (std::size_t r = 0; r < active_rows_.size(); ++r) {
      const auto index = static_cast<Eigen::Index>(r);
      const bool posed = result && index < result->constraint_multipliers.size();
      modes.set(active_rows_[r], posed ? sign(result->constraint_multipliers(index)) : 0.0);
    }
  }

  // One plant output over the horizon, condensed: y(k+i) = phi_i start + G_i u(k-1) +
  // moves_i du, with start = A x + K e, phi_i = C A^(i-1) and G_m = D + sum_{j=1..m}
  // C A^(j-1) B the step response.
  struct Prediction {
    Eigen::MatrixXd start_gain;  // P x n: C A^(i-1)
    Eigen::VectorXd step;        // P: G_i
    Eigen::MatrixXd moves;       // P x M: G_(i-l) for i >= l

    Prediction() = default;
    Prediction(const StateSpaceModel& plant, Eigen::Index output, int horizon, int moves_count) {
      const Eigen::Index n = plant.A.rows();
      start_gain.resize(horizon, n);
      step.resize(horizon + 1);
      Eigen::RowVectorXd power = plant.C.row(output);  // C A^(i-1)
      step(0) = plant.D(output, 0);
      for (int i = 1; i <= horizon; ++i) {
        start_gain.row(i - 1) = power;
        step(i) = step(i - 1) + power.dot(plant.B.col(0));
        power = power * plant.A;
      }
      moves.setZero(horizon, moves_count);
      for (int i = 1; i <= horizon; ++i) {
        for (int l = 0; l < moves_count && l <= i; ++l) moves(i - 1, l) = step(i - l);
      }
      step = step.tail(horizon).eval();
    }
    Eigen::VectorXd free(const Eigen::VectorXd& start, double previous) const {
      return start_gain * start + step * previous;
    }
  };

  double period_ = 0.01, output_weight_ = 1.0, move_weight_ = 0.01;
  double u_min_ = -1.0, u_max_ = 1.0, du_max_ = kInfinity, setpoint_value_ = 0.0;
  double force_min_ = 0.0, force_max_ = kInfinity;
  Eigen::MatrixXd a_, cumulative_;
  std::optional<QpHessian> hessian_;  // factored once; empty while describing
  QpSettings settings_;
  bool warm_start_ = true;
  Eigen::VectorXd b_, k_;
  Eigen::RowVectorXd c_;
  double d_ = 0.0;
  Prediction predictions_, band_;
  PortId measurement_, setpoint_, deflection_rate_, command_;
  ModeId held_, relaxed_count_, failed_count_, iteration_count_;
  std::vector<ModeId> state_, active_moves_, active_rows_;
  ObservableId predicted_, relaxed_observable_, failed_observable_, iterations_observable_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Mpc, "control.mpc")
