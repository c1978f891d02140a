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
#include <limits>
#include <numeric>
#include <vector>

#include "solvers/linearize.hpp"
#include "solvers/serial_vector.hpp"
#include "solvers/static_equilibrium.hpp"

namespace hpsim {

namespace {

// Systems up to this size use dense LU: below it KLU's symbolic overhead dominates.
constexpr int kDenseThreshold = 12;
// Zero crossings at one instant beyond this count are chattering, not physics.
constexpr int kMaxEventsAtOneInstant = 100;

// Which entries of the assembled pattern have been nonzero in some Jacobian of the run:
// the pattern is what the structure detection proves can be nonzero, this is what was.
class EverNonzero {
 public:
  void track(const System& system) {
    column_starts_ = system.column_starts();
    row_indices_ = system.row_indices();
    seen_.assign(row_indices_.size(), 0);
  }
  // After the pattern grew, the entries seen so far move to their places in the new one.
  void follow_growth(const System& system) {
    std::vector<char> moved(system.nonzeros(), 0);
    const auto& starts = system.column_starts();
    const auto& rows = system.row_indices();
    for (std::size_t col = 0; col + 1 < column_starts_.size(); ++col) {
      for (auto k = column_starts_[col]; k < column_starts_[col + 1]; ++k) {
        if (!seen_[k]) continue;
        const auto found =
            std::find(rows.begin() + starts[col], rows.begin() + starts[col + 1], row_indices_[k]);
        moved[found - rows.begin()] = 1;
      }
    }
    column_starts_ = starts;
    row_indices_ = rows;
    seen_ = std::move(moved);
  }
  void record(const std::vector<double>& values) {
    for (std::size_t k = 0; k < values.size(); ++k) seen_[k] |= values[k] != 0.0 ? 1 : 0;
  }
  std::size_t count() const { return std::count(seen_.begin(), seen_.end(), 1); }

 private:
  std::vector<std::int64_t> column_starts_, row_indices_;
  std::vector<char> seen_;
};

struct CallbackData {
  System* system = nullptr;
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  double max_wall = 0.0;  // s; 0: no limit
  long residuals = 0;
  bool sparse = true;
  std::vector<double> sparse_values;  // the Jacobian's CSC values, as System gives them
  SUNLinearSolver solver = nullptr;   // KLU, told when the pattern grows
  int pattern_version = 0;            // of the pattern the matrix was made for
  EverNonzero ever_nonzero;
  std::exception_ptr exception;
  std::string last_ida_message;
};

// Throws when the run is over its wall-time limit or has been interrupted.
void check_limits(const CallbackData& data, double t) {
  if (interruption_signal() != 0) throw_if_interrupted(fmt::format("at t = {:.9g} s", t));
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
    // The interruption flag is read at every residual, so a large model whose residuals are
    // slow still stops at once; the clock only every 64, to keep it off the hot path.
    if (interruption_signal() != 0 || ++data->residuals % 64 == 0) check_limits(*data, t);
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
    check_limits(*data, t);
    const bool finite =
        system.jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), cj, data->sparse_values);
    const bool grown = data->pattern_version != system.pattern_version();
    if (grown) {
      data->ever_nonzero.follow_growth(system);
      data->pattern_version = system.pattern_version();
    }
    data->ever_nonzero.record(data->sparse_values);
    if (data->sparse) {
      if (grown) {
        // A matrix of the new size, and a new symbolic analysis.
        const auto nonzeros = static_cast<sunindextype>(system.nonzeros());
        SUNLinSol_KLUReInit(data->solver, jacobian, nonzeros, SUNKLU_REINIT_FULL);
      }
      std::copy(system.column_starts().begin(), system.column_starts().end(),
                SM_INDEXPTRS_S(jacobian));
      std::copy(system.row_indices().begin(), system.row_indices().end(), SM_INDEXVALS_S(jacobian));
      std::copy(data->sparse_values.begin(), data->sparse_values.end(), SM_DATA_S(jacobian));
    } else {
      SUNMatZero(jacobian);
      const auto& starts = system.column_starts();
      const auto& rows = system.row_indices();
      for (int col = 0; col < system.size(); ++col) {
        sunrealtype* column = SUNDenseMatrix_Column(jacobian, col);
        for (auto k = starts[col]; k < starts[col + 1]; ++k)
          column[rows[k]] = data->sparse_values[k];
      }
    }
    return finite ? 0 : 1;  // 1: recoverable, as for a residual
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

// How far `value` lies outside `range` (its bounds widened by its tolerance), >= 0; a
// value inside gives minus its distance to the nearer bound; a NaN is outside by infinity.
double distance_outside(const RangeSpec& range, double value) {
  if (std::isnan(value)) return kInfinity;
  const Bounds& bounds = range.bounds;
  const double lowest = bounds.lower - range.tolerance;
  const double highest = bounds.upper + range.tolerance;
  // An open bound without slack excludes the bound itself: a gas volume of exactly 0.
  const double at_open_bound = std::numeric_limits<double>::min();
  if (value < lowest || (bounds.lower_open && range.tolerance == 0.0 && value == lowest))
    return std::max(lowest - value, at_open_bound);
  if (value > highest || (bounds.upper_open && range.tolerance == 0.0 && value == highest))
    return std::max(value - highest, at_open_bound);
  return -std::min(value - lowest, highest - value);
}

std::string bounds_text(const RangeSpec& range, const std::string& unit) {
  std::string text = range.bounds.to_string(unit);
  if (range.tolerance > 0.0) {
    text += fmt::format(" (within {:g}{})", range.tolerance,
                        unit.empty() || unit == "1" ? "" : " " + unit);
  }
  return text;
}

class Integrator {
 public:
  Integrator(System& system, const SimulationSettings& settings, RunMonitor* monitor)
      : system_(system), settings_(settings), monitor_(monitor) {
    // A destructor does not run for a constructor that throws (a static-equilibrium solve
    // that fails, a bad setting): what was made so far is released here.
    try {
      set_up();
    } catch (...) {
      release();
      throw;
    }
  }

  ~Integrator() { release(); }

  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // The consistent state at t_start after any static solve or settling.
  void start_state(std::vector<double>& y, std::vector<double>& yp) {
    start(settings_.t_start);
    const double* values = N_VGetArrayPointer(y_);
    const double* rates = N_VGetArrayPointer(yp_);
    y.assign(values, values + system_.size());
    yp.assign(rates, rates + system_.size());
  }

  SolverStatistics run(OutputSink& sink) {
    const double t0 = settings_.t_start;
    const double t_end = settings_.t_end;
    const double interval = settings_.output_interval;
    next_sample_.assign(system_.sample_groups().size(), 0);
    for (std::size_t g = 0; g < next_sample_.size(); ++g) {
      const auto& group = system_.sample_groups()[g];
      next_sample_[g] =
          static_cast<long long>(std::ceil((t0 - group.offset) / group.period - 1e-9));
      next_sample_[g] = std::max(next_sample_[g], 0LL);
    }

    double t = t0;
    start(t0);
    discrete_change(t, t0 + interval, Stop::kStopTime, [&] { return fire_samples(t); });
    make_modes_consistent(t, t0 + interval);  // modes set from the start state agree with it
    check_ranges(t);
    record(sink, t, y_, yp_);
    long long output_index = 1;
    auto output_time = [&] {
      return std::min(t0 + static_cast<double>(output_index) * interval, t_end);
    };

    // The next stop is fixed until it is reached or a discrete change moves it: asked
    // again a hair before a time event, a component may already name the one after it.
    // A time event at the current time (a component's arithmetic may put the event it was
    // stopped at an ulp after it) has been handled by the restart there: the one after it
    // is next. Stopping at it again would ask IDA to step by nothing.
    double time_event = kInfinity;  // the next time a component's equations jump
    auto next_stop = [&] {
      time_event = system_.next_time_event(t);
      while (same_time(time_event, t)) {
        time_event = system_.next_time_event(time_event + time_tolerance(t));
      }
      double stop = std::min(t_end, time_event);
      for (std::size_t g = 0; g < next_sample_.size(); ++g) stop = std::min(stop, sample_time(g));
      check(IDASetStopTime(ida_, stop), "IDASetStopTime");
      return stop;
    };
    double t_stop = next_stop();
    while (t < t_end && !same_time(t, t_end)) {
      sunrealtype t_reached = t;
      // Also between steps: interpolated outputs call no residual.
      check_limits(data_, t);
      // One step at a time, so that every accepted step's state is checked against the
      // physical ranges; outputs are interpolated within the step.
      const int flag =
          IDASolve(ida_, std::min(output_time(), t_stop), &t_reached, y_, yp_, IDA_ONE_STEP);
      if (flag < 0) fail(flag, "integration");
      // IDA counts max_steps within one call; taking one step per call, the count is ours.
      if (++steps_since_output_ > settings_.max_steps) {
        data_.last_ida_message =
            fmt::format("more than max_steps = {} steps without reaching the next output time",
                        settings_.max_steps);
        fail(IDA_TOO_MUCH_WORK, "integration");
      }
      for (double t_output = output_time(); t_output < t_reached && !same_time(t_output, t_reached);
           t_output = output_time()) {
        check(IDAGetDky(ida_, t_output, 0, output_y_), "IDAGetDky");
        check(IDAGetDky(ida_, t_output, 1, output_yp_), "IDAGetDky");
        record(sink, t_output, output_y_, output_yp_);
        ++output_index;
      }
      t = t_reached;
      check_ranges(t);
      if (flag == IDA_ROOT_RETURN) {
        std::vector<int> found(system_.num_zero_crossings());
        check(IDAGetRootInfo(ida_, found.data()), "IDAGetRootInfo");
        count_event_at(t, found);
        discrete_change(t, t + interval, Stop::kRoot, [&] {
          system_.handle_zero_crossings(t, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_),
                                        found.data());
          ++statistics_.zero_crossing_events;
          return true;
        });
        t_stop = next_stop();
      } else if (same_time(t, t_stop)) {
        // A sample hit at t_end runs too, so the last output row shows what it held.
        time_event_due_ = same_time(time_event, t);
        discrete_change(t, t + interval, Stop::kStopTime,
                        [&] { return fire_samples(t) || time_event_due_; });
        if (!same_time(t, t_end)) t_stop = next_stop();
      }
      // Outputs at an event instant show the values after it (right-continuous).
      if (same_time(t, output_time())) {
        record(sink, t, y_, yp_);
        ++output_index;
      }
    }
    collect_statistics();
    for (const System::Incident& incident : system_.incidents()) {
      statistics_.incidents.push_back(Incident{system_.model().components[incident.component].name,
                                               incident.spec->name, incident.spec->description,
                                               incident.count});
    }
    for (int index : violation_order_) statistics_.violations.push_back(violations_[index]);
    return statistics_;
  }

 private:
  // Creates IDA and its solver, the vectors, and the start state.
  void set_up() {
    System& system = system_;
    const SimulationSettings& settings = settings_;
    data_.system = &system;
    const auto n = static_cast<sunindextype>(system.size());
    if (n == 0) throw SimulationError("the model has no unknowns to integrate");
    check_time_resolution();
    check(SUNContext_Create(nullptr, &context_), "SUNContext_Create");
    y_ = new_serial_vector(n, context_);
    yp_ = new_serial_vector(n, context_);
    output_y_ = new_serial_vector(n, context_);
    output_yp_ = new_serial_vector(n, context_);
    weights_ = new_serial_vector(n, context_);
    std::vector<double> start = system.start_y();
    if (settings.start_at_equilibrium) {
      solve_static_equilibrium(system, settings.t_start, start);
    } else if (!system.model().trim.empty()) {
      // The trim's rest state: where a settle starts; a given start only takes its values.
      std::vector<double> rest = start;
      statistics_.trim_steps = solve_trimmed_rest(system, settings.t_start, settings.settle_time,
                                                  settings.settle_damping, rest)
                                   .steps;
      if (settings.start_settled) start = rest;
    }
    statistics_.trimmed = system.trimmed();
    std::copy(start.begin(), start.end(), N_VGetArrayPointer(y_));
    std::copy(system.start_yp().begin(), system.start_yp().end(), N_VGetArrayPointer(yp_));
    ida_ = IDACreate(context_);
    check(IDASetErrHandlerFn(ida_, error_handler, &data_), "IDASetErrHandlerFn");
    data_.max_wall = settings.max_wall;
    check(IDAInit(ida_, residual_callback, settings.t_start, y_, yp_), "IDAInit");
    check(IDASetUserData(ida_, &data_), "IDASetUserData");
    N_Vector atol = new_serial_vector(n, context_);
    for (sunindextype i = 0; i < n; ++i) {
      N_VGetArrayPointer(atol)[i] = settings.atol * system.nominal()[i];
    }
    check(IDASVtolerances(ida_, settings.rtol, atol), "IDASVtolerances");
    N_VDestroy(atol);
    N_Vector id = new_serial_vector(n, context_);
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
      init_roots();
    }
    data_.sparse = settings.linear_solver == "klu" ||
                   (settings.linear_solver == "auto" && n > kDenseThreshold);
    if (data_.sparse) {
      matrix_ =
          SUNSparseMatrix(n, n, static_cast<sunindextype>(system.nonzeros()), CSC_MAT, context_);
      solver_ = SUNLinSol_KLU(y_, matrix_, context_);
      check(SUNLinSol_KLUSetOrdering(solver_, settings.klu_ordering), "SUNLinSol_KLUSetOrdering");
      data_.solver = solver_;
      statistics_.linear_solver = "klu";
    } else {
      matrix_ = SUNDenseMatrix(n, n, context_);
      solver_ = SUNLinSol_Dense(y_, matrix_, context_);
      statistics_.linear_solver = "dense";
    }
    check(IDASetLinearSolver(ida_, solver_, matrix_), "IDASetLinearSolver");
    check(IDASetJacFn(ida_, jacobian_callback), "IDASetJacFn");
    statistics_.unknowns = system.size();
    statistics_.nonzeros = system.nonzeros();
    data_.pattern_version = system.pattern_version();
    data_.ever_nonzero.track(system);
    first_violation_.assign(system.range_checks().size(), -1);
  }

  // Each release ignores what was never made.
  void release() {
    IDAFree(&ida_);
    if (solver_ != nullptr) SUNLinSolFree(solver_);
    if (matrix_ != nullptr) SUNMatDestroy(matrix_);
    for (N_Vector vector : {y_, yp_, output_y_, output_yp_, weights_}) {
      if (vector != nullptr) N_VDestroy(vector);
    }
    if (context_ != nullptr) SUNContext_Free(&context_);
    solver_ = nullptr;
    matrix_ = nullptr;
    y_ = yp_ = output_y_ = output_yp_ = weights_ = nullptr;
  }

  // Times within the clock's tolerance; an infinite time (no event yet, none to come) is
  // the same as itself only.
  static bool same_time(double a, double b) {
    return std::isfinite(b) ? std::fabs(a - b) <= time_tolerance(b) : a == b;
  }
  static double time_tolerance(double t) { return 1e-12 * std::max(1.0, std::fabs(t)); }

  double sample_time(std::size_t group) const {
    const auto& sampled = system_.sample_groups()[group];
    return sampled.offset + static_cast<double>(next_sample_[group]) * sampled.period;
  }

  void check(int flag, const char* call) {
    if (flag < 0) fail(flag, call);
  }

  // A double resolves t only to about 1e-16 |t|: far from t = 0 an output interval, let
  // alone a step, can be below what the clock can tell apart.
  static double time_resolution(double t) {
    return std::numeric_limits<double>::epsilon() * std::fabs(t);
  }

  void check_time_resolution() const {
    const double latest = std::max(std::fabs(settings_.t_start), std::fabs(settings_.t_end));
    if (settings_.output_interval > 1e3 * time_resolution(latest)) return;
    throw SimulationError(fmt::format(
        "simulation cannot start: near t = {:.6g} s a double resolves time only to about {:.3g} "
        "s, and the output interval ({:.3g} s) is not far above that\nhint: start the run "
        "nearer t = 0 (t_start), or record less often",
        latest, time_resolution(latest), settings_.output_interval));
  }

  // Settling, consistent values and modes at t0: what both a run and start_state() begin with.
  void start(double t0) {
    if (settings_.start_settled) settle(t0);
    make_consistent(t0 + settings_.output_interval);
    if (system_.initialize_modes(t0, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_))) {
      restart(t0, t0 + settings_.output_interval);
    }
    if (settings_.start_settled) report_rest_at_limits(t0);
  }

  // Applies a discrete change at t (`change` fires events or runs samples and says whether
  // it ran anything), restarts the solver, and then switches every mode that the new
  // state contradicts: a zero-crossing function left positive (see
  // Component::zero_crossings) fires at once, and the solver restarts again, until none
  // is. IDA compares signs only from a restart on, so without this a tyre whose road
  // stepped away from it at a sample hit would never lift off. A sample hit after which
  // every sampled component holds what it held changes nothing the DAE sees: no restart.
  enum class Stop { kRoot, kStopTime };
  template <class Change>
  void discrete_change(double t, double t_next, Stop stop, Change&& change) {
    const std::vector<double> modes_before = system_.modes();
    if (!change()) return;
    if (stop == Stop::kStopTime && !time_event_due_ && system_.modes() == modes_before) return;
    restart(t, t_next);
    make_modes_consistent(t, t_next);
  }

  void make_modes_consistent(double t, double t_next) {
    const int n = system_.num_zero_crossings();
    if (n == 0) return;
    std::vector<double> g(n);
    std::vector<int> crossed(n);
    for (int round = 0;; ++round) {
      system_.zero_crossings(t, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_), g.data());
      bool any = false;
      for (int i = 0; i < n; ++i) {
        crossed[i] = g[i] > 0.0 ? 1 : 0;
        any = any || crossed[i] != 0;
      }
      if (!any) return;
      if (round >= kMaxEventsAtOneInstant) fail_chattering(t, crossed);
      system_.handle_zero_crossings(t, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_),
                                    crossed.data());
      statistics_.zero_crossing_events += std::count(crossed.begin(), crossed.end(), 1);
      restart(t, t_next);
      check_limits(data_, t);
    }
  }

  void count_event_at(double t, const std::vector<int>& found) {
    if (same_time(t, last_event_time_)) {
      if (++events_at_instant_ > kMaxEventsAtOneInstant) fail_chattering(t, found);
    } else {
      events_at_instant_ = 0;
      last_event_time_ = t;
    }
  }

  // Runs the sampled components due at t, rank by rank (System::sample_rank): before a
  // rank runs, the signals are made consistent with what the ranks before it output.
  bool fire_samples(double t) {
    std::vector<int> due;
    for (std::size_t g = 0; g < next_sample_.size(); ++g) {
      if (!same_time(sample_time(g), t)) continue;
      const auto& members = system_.sample_groups()[g].components;
      due.insert(due.end(), members.begin(), members.end());
      ++next_sample_[g];
      ++statistics_.sample_hits;
    }
    if (due.empty()) return false;
    std::stable_sort(due.begin(), due.end(),
                     [&](int a, int b) { return system_.sample_rank(a) < system_.sample_rank(b); });
    for (auto first = due.begin(); first != due.end();) {
      const int rank = system_.sample_rank(*first);
      const auto last =
          std::find_if(first, due.end(), [&](int c) { return system_.sample_rank(c) != rank; });
      // What the ranks before output reaches this one through the signal blocks: the
      // states are continuous at t, so re-evaluating the signals is all a restart would do.
      const double* state =
          first == due.begin()
              ? N_VGetArrayPointer(y_)
              : system_.with_signals_refreshed(t, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_));
      system_.run_samples(std::vector<int>(first, last), t, state, N_VGetArrayPointer(yp_));
      first = last;
    }
    return true;
  }

  // Checks every declared physical range at the current state (an accepted step, or the
  // state after a discrete change). Under on_violation: error the first violation stops
  // the run; under warn it is reported once and the run goes on.
  void check_ranges(double t) {
    const auto& checks = system_.range_checks();
    if (checks.empty()) return;
    range_values_.resize(checks.size());
    system_.range_values(t, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_), range_values_.data());
    distances_.resize(checks.size());
    const bool compare = previous_distances_.size() == checks.size();
    for (std::size_t k = 0; k < checks.size(); ++k) {
      distances_[k] = distance_outside(checks[k].range, range_values_[k]);
      if (distances_[k] < 0.0) continue;
      // Where the bound was crossed, between the last check inside and this one.
      double crossing = t;
      if (compare && previous_distances_[k] < 0.0 && std::isfinite(distances_[k])) {
        crossing = previous_check_time_ + (t - previous_check_time_) * -previous_distances_[k] /
                                              (distances_[k] - previous_distances_[k]);
      }
      record_violation(k, t, range_values_[k], distances_[k], crossing);
    }
    previous_distances_.swap(distances_);
    previous_check_time_ = t;
  }

  void record_violation(std::size_t check_index, double t, double value, double distance,
                        double crossing) {
    int& index = first_violation_[check_index];
    if (index >= 0) {
      RangeViolation& seen = violations_[index];
      ++seen.steps;
      if (distance > worst_distance_[index]) {
        worst_distance_[index] = distance;
        seen.worst_time = t;
        seen.worst_value = value;
      }
      return;
    }
    const RangeCheck& check = system_.range_checks()[check_index];
    const ComponentInstance& instance = system_.model().components[check.component];
    const Declaration& declaration = instance.component->declaration();
    RangeViolation violation;
    violation.component = instance.name;
    violation.type = instance.type->name;
    violation.location = instance.location;
    violation.subject = declaration.range_subject(check.range);
    violation.unit = declaration.range_unit(check.range);
    violation.bounds = bounds_text(check.range, violation.unit);
    violation.description = check.range.description;
    violation.time = violation.worst_time = t;
    violation.crossing_time = crossing;
    violation.value = violation.worst_value = value;
    violation.steps = 1;
    if (settings_.on_violation == ViolationPolicy::kError) {
      throw SimulationError(fmt::format(
          "simulation stopped at t = {:.9g} s: {}\nhint: the model has left the range its "
          "equations hold in; look at what drives it there (a flow drawn from a closed volume, "
          "a load beyond what the design carries, a parameter far from its usual value). With "
          "on_violation: warn the run goes on and lists every variable that leaves its range",
          t, violation.message()));
    }
    index = static_cast<int>(violations_.size());
    violations_.push_back(violation);
    worst_distance_.push_back(distance);
    violation_order_.push_back(index);
    if (monitor_ != nullptr) monitor_->warning(violation.message());
  }

  // After `start: settle`: a variable resting at or beyond a bound of its range (a damper
  // on its end stop) makes a start state nobody wants, even within the range's tolerance.
  void report_rest_at_limits(double t) {
    const auto& checks = system_.range_checks();
    if (checks.empty() || monitor_ == nullptr) return;
    std::vector<double> values(checks.size());
    system_.range_values(t, N_VGetArrayPointer(y_), N_VGetArrayPointer(yp_), values.data());
    for (std::size_t k = 0; k < checks.size(); ++k) {
      RangeSpec exact = checks[k].range;
      exact.tolerance = 0.0;
      if (distance_outside(exact, values[k]) < 0.0) continue;
      const Declaration& declaration =
          system_.model().components[checks[k].component].component->declaration();
      const std::string unit = declaration.range_unit(exact);
      monitor_->warning(fmt::format(
          "{}: {} rests at the limit of its range after `start: settle`: {} = {:.6g} {}, range "
          "{} ({}); the model starts there",
          system_.model().components[checks[k].component].location.to_string(),
          system_.component_label(checks[k].component), declaration.range_subject(exact), values[k],
          unit, bounds_text(exact, unit), exact.description));
    }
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
    if (system_.num_zero_crossings() > 0) init_roots();
    collect_statistics();
    check(IDAReInit(ida_, t0, y_, yp_), "IDAReInit");
  }

  // Root finding on every zero crossing, for rises only: a falling function moves further
  // into its mode (see Component::zero_crossings).
  void init_roots() {
    check(IDARootInit(ida_, system_.num_zero_crossings(), zero_crossing_callback), "IDARootInit");
    std::vector<int> rising(system_.num_zero_crossings(), 1);
    check(IDASetRootDirection(ida_, rising.data()), "IDASetRootDirection");
  }

  // IDACalcIC iterates with a step of 1/1000 of the look-ahead to t_next: from a far
  // output time (hours of run, a 1e7 s interval) that step would dwarf the model's own time
  // scales and the iteration diverge, so the look-ahead is at most 1 s.
  void make_consistent(double t_next) {
    sunrealtype t_now = settings_.t_start;
    IDAGetCurrentTime(ida_, &t_now);
    const int flag = IDACalcIC(ida_, IDA_YA_YDP_INIT, std::min(t_next, t_now + 1.0));
    if (flag < 0) fail(flag, "initial conditions");
    check(IDAGetConsistentIC(ida_, y_, yp_), "IDAGetConsistentIC");
  }

  void restart(double t, double t_next) {
    collect_statistics();  // IDAReInit zeroes IDA's counters
    // The first step after a restart: a tenth of the last one, rather than IDA's guess from
    // the distance to the next output (a thousandth of it: a microsecond at 1 ms outputs,
    // then many steps to grow back). The step the model took just before is the better
    // measure of its time scale; the tenth leaves room for the discontinuity.
    sunrealtype last = 0.0;
    if (settings_.initial_step <= 0.0 && IDAGetLastStep(ida_, &last) == IDA_SUCCESS && last > 0.0)
      check(IDASetInitStep(ida_, 0.1 * last), "IDASetInitStep");
    check(IDAReInit(ida_, t, y_, yp_), "IDAReInit");
    ++statistics_.restarts;
    make_consistent(t_next);
  }

  void record(OutputSink& sink, double t, N_Vector y, N_Vector yp) {
    steps_since_output_ = 0;
    outputs_.resize(system_.model().outputs.size());
    system_.outputs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), outputs_.data());
    sink.record(t, outputs_);
  }

  void collect_statistics() {
    statistics_.nonzeros = system_.nonzeros();
    statistics_.nonzeros_ever_nonzero = data_.ever_nonzero.count();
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
    sunrealtype t_now = settings_.t_start;
    IDAGetCurrentTime(ida_, &t_now);
    if (data_.exception) {
      try {
        std::rethrow_exception(data_.exception);
      } catch (const ComponentError& error) {
        // The component names the time it was evaluated at; IDA's is the last step.
        throw SimulationError(fmt::format(
            "simulation failed during {}: {}\n  (the last accepted step was at t = {:.9g} s)",
            stage, error.what(), t_now));
      }
    }
    std::string text = fmt::format("simulation failed at t = {:.9g} s during {}: {}", t_now, stage,
                                   flag_name(flag));
    // A non-finite value is the cause whatever IDA's flag says: it goes first.
    const auto& bad = system_.first_non_finite();
    if (bad) {
      text +=
          bad->column.empty()
              ? fmt::format("\n  non-finite residual at t = {:.9g} s in component '{}' ({})",
                            bad->time, bad->component, bad->row)
              : fmt::format(
                    "\n  non-finite Jacobian entry at t = {:.9g} s in component '{}': d({})/d({})",
                    bad->time, bad->component, bad->row, bad->column);
    }
    if (!data_.last_ida_message.empty()) text += "\n  IDA: " + data_.last_ida_message;
    text += largest_errors();
    for (int index : violation_order_)
      text += "\n  earlier, outside its physical range: " + violations_[index].message();
    const std::vector<double> y(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + system_.size());
    const std::vector<double> yp(N_VGetArrayPointer(yp_), N_VGetArrayPointer(yp_) + system_.size());
    const std::string unconnected = unconnected_ports();
    if (!unconnected.empty()) {
      text += "\n  ports connected to nothing (zero " + unconnected;
    }
    double step = 0.0;
    IDAGetCurrentStep(ida_, &step);
    const double resolution = 1e3 * time_resolution(t_now);
    if (bad) {
      text +=
          "\nhint: a component computed a value that is not a number (a square root or power of "
          "a negative value, a division by zero): look at its parameters and at the state named "
          "above; a physical-range warning before the failure usually shows how it got there";
    } else if (const auto singular = singular_unknowns(system_, t_now, y, yp)) {
      text += "\n  " + *singular;
      text +=
          "\nhint: a net or circuit that has no storage and nothing imposing its value (a "
          "pressure no volume, tank or source holds; a velocity no mass or ground holds), or "
          "two components fixing the same unknown: add the missing element or remove the extra "
          "one";
    } else if ((flag == IDA_CONV_FAIL || flag == IDA_ERR_FAIL || flag == IDA_TOO_MUCH_WORK) &&
               step > 0.0 && step <= resolution) {
      text += fmt::format(
          "\nhint: at t = {:.6g} s a double resolves time only to about {:.3g} s, and the step "
          "the model needs ({:.3g} s) is below that: run over a shorter span, or start it "
          "nearer t = 0 (t_start)",
          t_now, time_resolution(t_now), step);
    } else if (flag == IDA_TOO_MUCH_WORK && step > 0.0 &&
               settings_.output_interval / step > 0.5 * static_cast<double>(settings_.max_steps)) {
      text += fmt::format(
          "\nhint: at the step size the model needs here ({:.3g} s) one output interval "
          "({:.3g} s) takes about {:.3g} steps, more than max_steps = {}: record more often "
          "(output_interval), or raise simulation.max_steps",
          step, settings_.output_interval, settings_.output_interval / step, settings_.max_steps);
    } else if (!unconnected.empty()) {
      text +=
          "\nhint: an open port carries no flow, force or torque; a component that needs one "
          "there (a spring whose far end moves with nothing, a cylinder chamber with no fluid "
          "path) leaves the DAE without a solution: connect the ports above, or declare the "
          "ones meant to stay open";
    } else {
      text += "\nhint: " + hint_for(flag);
    }
    throw SimulationError(text);
  }

  // "flow, force or torque): 'spring.b', 'cyl.rebound'", or "" when every port is connected.
  std::string unconnected_ports() const {
    std::string names;
    for (const UnconnectedPort& open : system_.unconnected_ports()) {
      names += fmt::format("{}'{}'", names.empty() ? "" : ", ",
                           system_.model().port_name(PortRef{open.component, open.port}));
    }
    return names.empty() ? names : "flow, force or torque): " + names;
  }

  // The variables with the largest weighted local error estimate.
  std::string largest_errors() {
    const int n = system_.size();
    N_Vector errors = new_serial_vector(n, context_);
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
  RunMonitor* monitor_ = nullptr;
  CallbackData data_;
  SUNContext context_ = nullptr;
  void* ida_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector yp_ = nullptr;
  N_Vector output_y_ = nullptr;  // interpolated at an output time
  N_Vector output_yp_ = nullptr;
  N_Vector weights_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  SolverStatistics statistics_;
  std::vector<double> outputs_;
  std::vector<long long> next_sample_;
  long long steps_since_output_ = 0;
  int events_at_instant_ = 0;
  bool time_event_due_ = false;  // a component's equations jump at the current stop
  double last_event_time_ = -kInfinity;
  std::vector<double> range_values_;
  std::vector<double> distances_, previous_distances_;  // distance_outside() per check
  double previous_check_time_ = 0.0;
  std::vector<int> first_violation_;  // per range check: index into violations_, or -1
  std::vector<RangeViolation> violations_;
  std::vector<double> worst_distance_;
  std::vector<int> violation_order_;
};

}  // namespace

std::string RangeViolation::message() const {
  const std::string where = location.line > 0 ? location.to_string() + ": " : "";
  const std::string unit_suffix = unit.empty() || unit == "1" ? "" : " " + unit;
  const std::string crossed =
      crossing_time < time ? fmt::format(" (it crossed the bound near t = {:.6g} s)", crossing_time)
                           : "";
  return fmt::format(
      "{}component '{}' ({}): at t = {:.9g} s {} = {:.6g}{} left its physical range {}{} ({})",
      where, component, type, time, subject, value, unit_suffix, bounds, crossed, description);
}

std::vector<std::string> summarize_warnings(const SolverStatistics& statistics) {
  std::vector<std::string> lines;
  if (!statistics.violations.empty()) {
    lines.push_back(fmt::format(
        "{} variable{} left {} physical range (on_violation: warn):", statistics.violations.size(),
        statistics.violations.size() == 1 ? "" : "s",
        statistics.violations.size() == 1 ? "its" : "their"));
  }
  for (const RangeViolation& v : statistics.violations) {
    const std::string unit = v.unit.empty() || v.unit == "1" ? "" : " " + v.unit;
    lines.push_back(fmt::format(
        "  component '{}' ({}) {}: first at t = {:.6g} s ({:.6g}{}), farthest at t = {:.6g} s "
        "({:.6g}{}), outside on {} accepted step{}; range {}",
        v.component, v.type, v.subject, v.time, v.value, unit, v.worst_time, v.worst_value, unit,
        v.steps, v.steps == 1 ? "" : "s", v.bounds));
  }
  for (const Incident& incident : statistics.incidents) {
    lines.push_back(fmt::format("component '{}': {} = {:g} ({})", incident.component, incident.name,
                                incident.count, incident.description));
  }
  return lines;
}

SolverStatistics simulate(System& system, const SimulationSettings& settings, OutputSink& sink,
                          RunMonitor* monitor) {
  try {
    Integrator integrator(system, settings, monitor);
    return integrator.run(sink);
  } catch (const ComponentError& error) {
    // Thrown outside IDA's callbacks: at a sample hit, an event, an output.
    throw SimulationError(fmt::format("simulation failed: {}", error.what()));
  }
}

void start_state(System& system, const SimulationSettings& settings, std::vector<double>& y,
                 std::vector<double>& yp) {
  try {
    Integrator integrator(system, settings, nullptr);
    integrator.start_state(y, yp);
  } catch (const ComponentError& error) {
    throw SimulationError(fmt::format("simulation failed: {}", error.what()));
  }
}

}  // namespace hpsim
