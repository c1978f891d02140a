#include "solvers/simulator.hpp"

#include <fmt/format.h>
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <numeric>
#include <vector>

#include "solvers/linearize.hpp"
#include "solvers/static_equilibrium.hpp"

namespace hpsim {

namespace {

// Systems up to this size use dense LU: below it KLU's symbolic overhead dominates.
constexpr int kDenseThreshold = 12;
// Zero crossings at one instant beyond this count are chattering, not physics.
constexpr int kMaxEventsAtOneInstant = 100;

struct CallbackData {
  System* system = nullptr;
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  double max_wall = 0.0;  // s; 0: no limit
  long residuals = 0;
  double time_reached = 0.0;
  bool sparse = true;
  std::vector<double> sparse_values;  // dense path: CSC values before scattering
  std::exception_ptr exception;
  std::string last_ida_message;
};

// Throws when the run is over its wall-time limit or has been interrupted.
void check_limits(const CallbackData& data, double t) {
  throw_if_interrupted(fmt::format("at t = {:.9g} s", t));
  if (data.max_wall <= 0.0) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - data.wall_start).count();
  if (elapsed > data.max_wall) {
    throw SimulationError(fmt::format(
        "simulation stopped at t = {:.9g} s: wall-time limit of {:g} s reached\nhint: the step "
        "may have collapsed (see `hpsim run` statistics of a shorter run), or raise the limit "
        "(--max-wall, or the study's max_wall setting)",
        t, data.max_wall));
  }
}

int residual_callback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user) {
  auto* data = static_cast<CallbackData*>(user);
  try {
    // Checked here, not only between outputs, so that a run stuck in tiny steps inside one
    // output interval still stops; every 64 residuals, to keep the clock off the hot path.
    if (++data->residuals % 64 == 0) check_limits(*data, t);
    const bool finite = data->system->residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
                                               N_VGetArrayPointer(r));
    return finite ? 0 : 1;  // 1: recoverable, IDA retries with a smaller step
  } catch (...) {
    data->exception = std::current_exception();
    return -1;
  }
}

int jacobian_callback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector /*r*/,
                      SUNMatrix jacobian, void* user, N_Vector, N_Vector, N_Vector) {
  auto* data = static_cast<CallbackData*>(user);
  System& system = *data->system;
  try {
    if (data->sparse) {
      std::copy(system.column_starts().begin(), system.column_starts().end(),
                SM_INDEXPTRS_S(jacobian));
      std::copy(system.row_indices().begin(), system.row_indices().end(), SM_INDEXVALS_S(jacobian));
      system.jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), cj, SM_DATA_S(jacobian));
    } else {
      system.jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), cj,
                      data->sparse_values.data());
      SUNMatZero(jacobian);
      const auto& starts = system.column_starts();
      const auto& rows = system.row_indices();
      for (int col = 0; col < system.size(); ++col) {
        sunrealtype* column = SUNDenseMatrix_Column(jacobian, col);
        for (auto k = starts[col]; k < starts[col + 1]; ++k)
          column[rows[k]] = data->sparse_values[k];
      }
    }
    return 0;
  } catch (...) {
    data->exception = std::current_exception();
    return -1;
  }
}

int zero_crossing_callback(sunrealtype t, N_Vector y, N_Vector yp, sunrealtype* g, void* user) {
  auto* data = static_cast<CallbackData*>(user);
  try {
    data->system->zero_crossings(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), g);
    return 0;
  } catch (...) {
    data->exception = std::current_exception();
    return -1;
  }
}

void error_handler(int /*code*/, const char* module, const char* function, char* message,
                   void* user) {
  auto* data = static_cast<CallbackData*>(user);
  data->last_ida_message = fmt::format("{} ({} in {})", message, function, module);
}

std::string flag_name(int flag) {
  char* name = IDAGetReturnFlagName(flag);
  std::string text = name != nullptr ? name : fmt::format("flag {}", flag);
  std::free(name);
  return text;
}

std::string hint_for(int flag) {
  switch (flag) {
    case IDA_TOO_MUCH_WORK:
      return "the step size collapsed or the run is long: raise simulation.max_steps, or look "
             "for a fast oscillation or chattering switch in the variables above";
    case IDA_ERR_FAIL:
    case IDA_CONV_FAIL:
      return "the step size fell below its minimum: look for a discontinuity without an event, "
             "a parameter that makes the model far stiffer than intended, or an inconsistent "
             "state in the variables above";
    case IDA_LSETUP_FAIL:
    case IDA_LSOLVE_FAIL:
      return "the Jacobian is singular: a net with no capacitance and no flow path, a mass-less "
             "node, or a loop of imposed across values (DAE index > 1)";
    case IDA_RES_FAIL:
    case IDA_REP_RES_ERR:
      return "a residual could not be evaluated (see the component named above)";
    case IDA_NO_RECOVERY:
    case IDA_FIRST_RES_FAIL:
    case IDA_CONSTR_FAIL:
    case IDA_LINESEARCH_FAIL:
      return "no consistent initial state was found: check start values against the "
             "constraints (imposed pressures and motions, algebraic loops)";
    default:
      return "check the model's parameters and start values";
  }
}

class Integrator {
 public:
  Integrator(System& system, const SimulationSettings& settings)
      : system_(system), settings_(settings) {
    data_.system = &system;
    const auto n = static_cast<sunindextype>(system.size());
    if (n == 0) throw SimulationError("the model has no unknowns to integrate");
    check(SUNContext_Create(nullptr, &context_), "SUNContext_Create");
    y_ = N_VNew_Serial(n, context_);
    yp_ = N_VNew_Serial(n, context_);
    weights_ = N_VNew_Serial(n, context_);
    std::vector<double> start = system.start_y();
    if (settings.start_at_equilibrium) solve_static_equilibrium(system, settings.t_start, start);
    std::copy(start.begin(), start.end(), N_VGetArrayPointer(y_));
    std::copy(system.start_yp().begin(), system.start_yp().end(), N_VGetArrayPointer(yp_));
    ida_ = IDACreate(context_);
    check(IDASetErrHandlerFn(ida_, error_handler, &data_), "IDASetErrHandlerFn");
    data_.max_wall = settings.max_wall;
    check(IDAInit(ida_, residual_callback, settings.t_start, y_, yp_), "IDAInit");
    check(IDASetUserData(ida_, &data_), "IDASetUserData");
    N_Vector atol = N_VNew_Serial(n, context_);
    for (sunindextype i = 0; i < n; ++i) {
      N_VGetArrayPointer(atol)[i] = settings.atol * system.nominal()[i];
    }
    check(IDASVtolerances(ida_, settings.rtol, atol), "IDASVtolerances");
    N_VDestroy(atol);
    N_Vector id = N_VNew_Serial(n, context_);
    std::copy(system.differential().begin(), system.differential().end(), N_VGetArrayPointer(id));
    check(IDASetId(ida_, id), "IDASetId");
    // Algebraic unknowns follow the states: leaving them out of the local error test
    // (forces, signals such as a measured acceleration) keeps the step set by the states.
    // A model without states keeps them in, or nothing would limit its step.
    const bool has_states = std::any_of(system.differential().begin(), system.differential().end(),
                                        [](double d) { return d > 0.5; });
    if (has_states) check(IDASetSuppressAlg(ida_, SUNTRUE), "IDASetSuppressAlg");
    N_VDestroy(id);
    check(IDASetMaxNumSteps(ida_, settings.max_steps), "IDASetMaxNumSteps");
    if (settings.max_step > 0) check(IDASetMaxStep(ida_, settings.max_step), "IDASetMaxStep");
    if (settings.initial_step > 0)
      check(IDASetInitStep(ida_, settings.initial_step), "IDASetInitStep");
    if (system.num_zero_crossings() > 0) {
      check(IDARootInit(ida_, system.num_zero_crossings(), zero_crossing_callback), "IDARootInit");
    }
    data_.sparse = settings.linear_solver == "klu" ||
                   (settings.linear_solver == "auto" && n > kDenseThreshold);
    if (data_.sparse) {
      matrix_ =
          SUNSparseMatrix(n, n, static_cast<sunindextype>(system.nonzeros()), CSC_MAT, context_);
      solver_ = SUNLinSol_KLU(y_, matrix_, context_);
      statistics_.linear_solver = "klu";
    } else {
      matrix_ = SUNDenseMatrix(n, n, context_);
      solver_ = SUNLinSol_Dense(y_, matrix_, context_);
      data_.sparse_values.resize(system.nonzeros());
      statistics_.linear_solver = "dense";
    }
    check(IDASetLinearSolver(ida_, solver_, matrix_), "IDASetLinearSolver");
    check(IDASetJacFn(ida_, jacobian_callback), "IDASetJacFn");
    statistics_.unknowns = system.size();
    statistics_.nonzeros = system.nonzeros();
  }

  ~Integrator() {
    IDAFree(&ida_);
    SUNLinSolFree(solver_);
    SUNMatDestroy(matrix_);
    N_VDestroy(y_);
    N_VDestroy(yp_);
    N_VDestroy(weights_);
    SUNContext_Free(&context_);
  }

  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // The consistent state at t_start after any static solve or settling.
  void start_state(std::vector<double>& y, std::vector<double>& yp) {
    const double t0 = settings_.t_start;
    if (settings_.start_settled) settle(t0);
    make_consistent(t0 + settings_.output_interval);
    if (system_.initialize_modes(t0, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_))) {
      restart(t0, t0 + settings_.output_interval);
    }
    const double* values = N_VGetArrayPointer(y_);
    const double* rates = N_VGetArrayPointer(yp_);
    y.assign(values, values + system_.size());
    yp.assign(rates, rates + system_.size());
  }

  SolverStatistics run(OutputSink& sink) {
    const double t0 = settings_.t_start;
    const double t_end = settings_.t_end;
    const double interval = settings_.output_interval;
    std::vector<long long> next_sample(system_.sample_groups().size());
    for (std::size_t g = 0; g < next_sample.size(); ++g) {
      const auto& group = system_.sample_groups()[g];
      next_sample[g] = static_cast<long long>(std::ceil((t0 - group.offset) / group.period - 1e-9));
      next_sample[g] = std::max(next_sample[g], 0LL);
    }
    auto sample_time = [&](std::size_t g) {
      const auto& group = system_.sample_groups()[g];
      return group.offset + static_cast<double>(next_sample[g]) * group.period;
    };
    auto same_time = [](double a, double b) {
      return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(b));
    };

    double t = t0;
    if (settings_.start_settled) settle(t0);
    make_consistent(t0 + interval);
    if (system_.initialize_modes(t, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_))) {
      restart(t, t0 + interval);
    }
    if (fire_samples(t, next_sample, sample_time, same_time)) restart(t, t0 + interval);
    record(sink, t);
    long long output_index = 1;
    int events_at_instant = 0;
    double last_event_time = -kInfinity;

    while (t < t_end && !same_time(t, t_end)) {
      const double t_output = std::min(t0 + static_cast<double>(output_index) * interval, t_end);
      double t_stop = std::min(t_end, system_.next_time_event(t));
      for (std::size_t g = 0; g < next_sample.size(); ++g)
        t_stop = std::min(t_stop, sample_time(g));
      check(IDASetStopTime(ida_, t_stop), "IDASetStopTime");
      const double t_out = std::min(t_output, t_stop);
      sunrealtype t_reached = t;
      // Also between outputs: interpolated outputs call no residual.
      check_limits(data_, t);
      const int flag = IDASolve(ida_, t_out, &t_reached, y_, yp_, IDA_NORMAL);
      if (flag < 0) fail(flag, "integration");
      t = t_reached;
      if (flag == IDA_ROOT_RETURN) {
        std::vector<int> found(system_.num_zero_crossings());
        check(IDAGetRootInfo(ida_, found.data()), "IDAGetRootInfo");
        if (same_time(t, last_event_time)) {
          if (++events_at_instant > kMaxEventsAtOneInstant) fail_chattering(t, found);
        } else {
          events_at_instant = 0;
          last_event_time = t;
        }
        system_.handle_zero_crossings(t, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_),
                                      found.data());
        ++statistics_.zero_crossing_events;
        restart(t, t + interval);
      } else if (same_time(t, t_stop)) {
        // A sample hit at t_end runs too, so the last output row shows what it held.
        const bool fired = fire_samples(t, next_sample, sample_time, same_time);
        if (!same_time(t, t_end) || fired) restart(t, t + interval);
      }
      // Outputs at an event instant show the values after it (right-continuous).
      if (same_time(t, t_output)) {
        record(sink, t);
        ++output_index;
      }
    }
    collect_statistics();
    return statistics_;
  }

 private:
  void check(int flag, const char* call) {
    if (flag < 0) fail(flag, call);
  }

  // Runs the sampled components due at t, rank by rank (System::sample_rank): before a
  // rank runs, the signals are made consistent with what the ranks before it output.
  template <class SampleTime, class SameTime>
  bool fire_samples(double t, std::vector<long long>& next_sample, SampleTime sample_time,
                    SameTime same_time) {
    std::vector<int> due;
    for (std::size_t g = 0; g < next_sample.size(); ++g) {
      if (!same_time(sample_time(g), t)) continue;
      const auto& members = system_.sample_groups()[g].components;
      due.insert(due.end(), members.begin(), members.end());
      ++next_sample[g];
      ++statistics_.sample_hits;
    }
    if (due.empty()) return false;
    std::stable_sort(due.begin(), due.end(),
                     [&](int a, int b) { return system_.sample_rank(a) < system_.sample_rank(b); });
    for (auto first = due.begin(); first != due.end();) {
      const int rank = system_.sample_rank(*first);
      const auto last =
          std::find_if(first, due.end(), [&](int c) { return system_.sample_rank(c) != rank; });
      if (first != due.begin()) restart(t, t + settings_.output_interval);
      system_.run_samples(std::vector<int>(first, last), t, N_VGetArrayPointer(y_),
                          N_VGetArrayPointer(yp_));
      first = last;
    }
    return true;
  }

  // A damped pseudo-transient at frozen time t0 until the mechanical velocities have died
  // out (Amesim's "stabilizing run"): the model settles on its springs, hydraulic circuits
  // keep their fluid, and the run then restarts from that state at t0.
  void settle(double t0) {
    system_.set_settling(true, t0, settings_.settle_damping);
    if (system_.num_zero_crossings() > 0) check(IDARootInit(ida_, 0, nullptr), "IDARootInit");
    make_consistent(t0 + 1e-3);
    const double step = settings_.settle_time / 100.0;
    for (int chunk = 1; chunk <= 100; ++chunk) {
      sunrealtype reached = t0;
      const int flag = IDASolve(ida_, t0 + chunk * step, &reached, y_, yp_, IDA_NORMAL);
      if (flag < 0) fail(flag, "settling (start: settle)");
      double fastest = 0.0;
      for (int var : system_.damped_velocities()) {
        fastest =
            std::max(fastest, std::fabs(N_VGetArrayPointer(y_)[var] - system_.start_y()[var]));
      }
      if (fastest < 1e-9) break;
    }
    for (int var : system_.damped_velocities())
      N_VGetArrayPointer(y_)[var] = system_.start_y()[var];
    system_.set_settling(false);
    if (system_.num_zero_crossings() > 0) {
      check(IDARootInit(ida_, system_.num_zero_crossings(), zero_crossing_callback), "IDARootInit");
    }
    collect_statistics();
    check(IDAReInit(ida_, t0, y_, yp_), "IDAReInit");
  }

  void make_consistent(double t_next) {
    const int flag = IDACalcIC(ida_, IDA_YA_YDP_INIT, t_next);
    if (flag < 0) fail(flag, "initial conditions");
    check(IDAGetConsistentIC(ida_, y_, yp_), "IDAGetConsistentIC");
  }

  void restart(double t, double t_next) {
    collect_statistics();  // IDAReInit zeroes IDA's counters
    check(IDAReInit(ida_, t, y_, yp_), "IDAReInit");
    ++statistics_.restarts;
    make_consistent(t_next);
  }

  void record(OutputSink& sink, double t) {
    outputs_.resize(system_.model().outputs.size());
    system_.outputs(t, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_), outputs_.data());
    sink.record(t, outputs_);
  }

  void collect_statistics() {
    long value = 0;
    IDAGetNumSteps(ida_, &value);
    statistics_.steps += value;
    IDAGetNumResEvals(ida_, &value);
    statistics_.residual_evaluations += value;
    IDAGetNumJacEvals(ida_, &value);
    statistics_.jacobian_evaluations += value;
    IDAGetNumNonlinSolvIters(ida_, &value);
    statistics_.nonlinear_iterations += value;
    IDAGetNumErrTestFails(ida_, &value);
    statistics_.error_test_failures += value;
    IDAGetNumNonlinSolvConvFails(ida_, &value);
    statistics_.convergence_failures += value;
  }

  [[noreturn]] void fail_chattering(double t, const std::vector<int>& found) {
    std::string names;
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (found[i] != 0)
        names += (names.empty() ? "" : ", ") + system_.zero_crossing_name(static_cast<int>(i));
    }
    throw SimulationError(fmt::format(
        "simulation failed at t = {:.9g} s: more than {} events at one instant (chattering) in "
        "zero crossing(s) {}\nhint: add hysteresis to the switching component, or check that its "
        "mode change moves the zero-crossing function away from zero",
        t, kMaxEventsAtOneInstant, names));
  }

  [[noreturn]] void fail(int flag, const std::string& stage) {
    if (data_.exception) std::rethrow_exception(data_.exception);
    sunrealtype t_now = settings_.t_start;
    IDAGetCurrentTime(ida_, &t_now);
    std::string text = fmt::format("simulation failed at t = {:.9g} s during {}: {}", t_now, stage,
                                   flag_name(flag));
    if (!data_.last_ida_message.empty()) text += "\n  IDA: " + data_.last_ida_message;
    if (const auto& bad = system_.first_non_finite()) {
      text += fmt::format("\n  non-finite residual at t = {:.9g} s in component '{}' ({})",
                          bad->time, bad->component, bad->row);
    }
    text += largest_errors();
    const std::vector<double> y(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + system_.size());
    const std::vector<double> yp(N_VGetArrayPointer(yp_), N_VGetArrayPointer(yp_) + system_.size());
    if (const auto singular = singular_unknowns(system_, t_now, y, yp)) {
      text += "\n  " + *singular;
      text +=
          "\nhint: a net or circuit that has no storage and nothing imposing its value (a "
          "pressure no volume, tank or source holds; a velocity no mass or ground holds), or "
          "two components fixing the same unknown: add the missing element or remove the extra "
          "one";
    } else {
      text += "\nhint: " + hint_for(flag);
    }
    throw SimulationError(text);
  }

  // The variables with the largest weighted local error estimate.
  std::string largest_errors() {
    const int n = system_.size();
    N_Vector errors = N_VNew_Serial(n, context_);
    std::string text;
    if (IDAGetErrWeights(ida_, weights_) == IDA_SUCCESS &&
        IDAGetEstLocalErrors(ida_, errors) == IDA_SUCCESS) {
      std::vector<int> order(n);
      std::iota(order.begin(), order.end(), 0);
      auto weighted = [&](int i) {
        return std::fabs(N_VGetArrayPointer(errors)[i] * N_VGetArrayPointer(weights_)[i]);
      };
      std::sort(order.begin(), order.end(),
                [&](int a, int b) { return weighted(a) > weighted(b); });
      const int shown = std::min(n, 5);
      if (shown > 0 && weighted(order[0]) > 0) {
        text += "\n  largest weighted local errors:";
        for (int k = 0; k < shown && weighted(order[k]) > 0; ++k) {
          const int i = order[k];
          const std::string owner = system_.variable_owner(i);
          text += fmt::format("\n    {:.3g}  {}{} = {:.6g}", weighted(i), system_.variable_name(i),
                              owner.empty() ? "" : " (component '" + owner + "')",
                              N_VGetArrayPointer(y_)[i]);
        }
      }
    }
    N_VDestroy(errors);
    return text;
  }

  System& system_;
  const SimulationSettings& settings_;
  CallbackData data_;
  SUNContext context_ = nullptr;
  void* ida_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector yp_ = nullptr;
  N_Vector weights_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  SolverStatistics statistics_;
  std::vector<double> outputs_;
};

}  // namespace

SolverStatistics simulate(System& system, const SimulationSettings& settings, OutputSink& sink) {
  Integrator integrator(system, settings);
  return integrator.run(sink);
}

void start_state(System& system, const SimulationSettings& settings, std::vector<double>& y,
                 std::vector<double>& yp) {
  Integrator integrator(system, settings);
  integrator.start_state(y, yp);
}

}  // namespace hpsim
