#include "solvers/simulator.hpp"

#include <fmt/format.h>
#include <ida/ida.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "solvers/integrator.hpp"
#include "solvers/serial_vector.hpp"
#include "solvers/static_equilibrium.hpp"

namespace hpsim {

namespace solvers_detail {

namespace {

// Systems up to this size use dense LU: below it KLU's symbolic overhead dominates.
constexpr int kDenseThreshold = 12;

}  // namespace

Integrator::Integrator(System& system, const SimulationSettings& settings, RunMonitor* monitor)
    : system_(system), settings_(settings), range_checks_(system, settings.on_violation, monitor) {
  data_.system = &system;
  const auto n = static_cast<sunindextype>(system.size());
  if (n == 0) throw SimulationError("the model has no unknowns to integrate");
  check_time_resolution();
  check(create_context(context_), "SUNContext_Create");
  const auto new_vector = [&] { return UniqueVector(new_serial_vector(n, context_.get())); };
  y_ = new_vector();
  yp_ = new_vector();
  output_y_ = new_vector();
  output_yp_ = new_vector();
  weights_ = new_vector();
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
  std::copy(start.begin(), start.end(), y_data());
  std::copy(system.start_yp().begin(), system.start_yp().end(), yp_data());
  ida_.reset(IDACreate(context_.get()));
  check(IDASetErrHandlerFn(ida_.get(), error_handler, &data_), "IDASetErrHandlerFn");
  data_.max_wall = settings.max_wall;
  check(IDAInit(ida_.get(), residual_callback, settings.t_start, y_.get(), yp_.get()), "IDAInit");
  check(IDASetUserData(ida_.get(), &data_), "IDASetUserData");
  {
    // IDA keeps a copy of the tolerances and of the id vector.
    const UniqueVector atol = new_vector();
    for (sunindextype i = 0; i < n; ++i) {
      N_VGetArrayPointer(atol.get())[i] = settings.atol * system.nominal()[i];
    }
    check(IDASVtolerances(ida_.get(), settings.rtol, atol.get()), "IDASVtolerances");
  }
  {
    const UniqueVector id = new_vector();
    std::copy(system.differential().begin(), system.differential().end(),
              N_VGetArrayPointer(id.get()));
    check(IDASetId(ida_.get(), id.get()), "IDASetId");
  }
  // Algebraic unknowns follow the states: leaving them out of the local error test
  // (forces, signals such as a measured acceleration) keeps the step set by the states.
  // A model without states keeps them in, or nothing would limit its step.
  const bool has_states = std::any_of(system.differential().begin(), system.differential().end(),
                                      [](double d) { return d > 0.5; });
  if (has_states) check(IDASetSuppressAlg(ida_.get(), SUNTRUE), "IDASetSuppressAlg");
  check(IDASetMaxNumSteps(ida_.get(), settings.max_steps), "IDASetMaxNumSteps");
  if (settings.max_step > 0) check(IDASetMaxStep(ida_.get(), settings.max_step), "IDASetMaxStep");
  if (settings.initial_step > 0)
    check(IDASetInitStep(ida_.get(), settings.initial_step), "IDASetInitStep");
  if (system.num_zero_crossings() > 0) {
    init_roots();
  }
  data_.sparse =
      settings.linear_solver == "klu" || (settings.linear_solver == "auto" && n > kDenseThreshold);
  if (data_.sparse) {
    matrix_.reset(SUNSparseMatrix(n, n, static_cast<sunindextype>(system.nonzeros()), CSC_MAT,
                                  context_.get()));
    solver_.reset(SUNLinSol_KLU(y_.get(), matrix_.get(), context_.get()));
    check(SUNLinSol_KLUSetOrdering(solver_.get(), settings.klu_ordering),
          "SUNLinSol_KLUSetOrdering");
    data_.solver = solver_.get();
    statistics_.linear_solver = "klu";
  } else {
    matrix_.reset(SUNDenseMatrix(n, n, context_.get()));
    solver_.reset(SUNLinSol_Dense(y_.get(), matrix_.get(), context_.get()));
    statistics_.linear_solver = "dense";
  }
  check(IDASetLinearSolver(ida_.get(), solver_.get(), matrix_.get()), "IDASetLinearSolver");
  check(IDASetJacFn(ida_.get(), jacobian_callback), "IDASetJacFn");
  statistics_.unknowns = system.size();
  statistics_.nonzeros = system.nonzeros();
  data_.pattern_version = system.pattern_version();
  data_.ever_nonzero.track(system);
}

void Integrator::start_state(std::vector<double>& y, std::vector<double>& yp) {
  start(settings_.t_start);
  const double* values = y_data();
  const double* rates = yp_data();
  y.assign(values, values + system_.size());
  yp.assign(rates, rates + system_.size());
}

SolverStatistics Integrator::run(OutputSink& sink) {
  const double t0 = settings_.t_start;
  const double t_end = settings_.t_end;
  const double interval = settings_.output_interval;
  next_sample_.assign(system_.sample_groups().size(), 0);
  for (std::size_t g = 0; g < next_sample_.size(); ++g) {
    const auto& group = system_.sample_groups()[g];
    next_sample_[g] = static_cast<long long>(std::ceil((t0 - group.offset) / group.period - 1e-9));
    next_sample_[g] = std::max(next_sample_[g], 0LL);
  }

  double t = t0;
  start(t0);
  discrete_change(t, t0 + interval, Stop::kStopTime, [&] { return fire_samples(t); });
  make_modes_consistent(t, t0 + interval);  // modes set from the start state agree with it
  range_checks_.check(t, y_data(), yp_data());
  record(sink, t, y_.get(), yp_.get());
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
    check(IDASetStopTime(ida_.get(), stop), "IDASetStopTime");
    return stop;
  };
  double t_stop = next_stop();
  while (t < t_end && !same_time(t, t_end)) {
    sunrealtype t_reached = t;
    // Also between steps: interpolated outputs call no residual.
    check_limits(data_, t);
    // One step at a time, so that every accepted step's state is checked against the
    // physical ranges; outputs are interpolated within the step.
    const int flag = IDASolve(ida_.get(), std::min(output_time(), t_stop), &t_reached, y_.get(),
                              yp_.get(), IDA_ONE_STEP);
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
      check(IDAGetDky(ida_.get(), t_output, 0, output_y_.get()), "IDAGetDky");
      check(IDAGetDky(ida_.get(), t_output, 1, output_yp_.get()), "IDAGetDky");
      record(sink, t_output, output_y_.get(), output_yp_.get());
      ++output_index;
    }
    t = t_reached;
    range_checks_.check(t, y_data(), yp_data());
    if (flag == IDA_ROOT_RETURN) {
      std::vector<int> found(system_.num_zero_crossings());
      check(IDAGetRootInfo(ida_.get(), found.data()), "IDAGetRootInfo");
      count_event_at(t, found);
      discrete_change(t, t + interval, Stop::kRoot, [&] {
        system_.handle_zero_crossings(t, y_data(), yp_data(), found.data());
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
      record(sink, t, y_.get(), yp_.get());
      ++output_index;
    }
  }
  collect_statistics();
  for (const System::Incident& incident : system_.incidents()) {
    statistics_.incidents.push_back(Incident{system_.model().components[incident.component].name,
                                             incident.spec->name, incident.spec->description,
                                             incident.count});
  }
  statistics_.violations = range_checks_.violations();
  return statistics_;
}

bool Integrator::same_time(double a, double b) {
  return std::isfinite(b) ? std::fabs(a - b) <= time_tolerance(b) : a == b;
}
double Integrator::time_tolerance(double t) { return 1e-12 * std::max(1.0, std::fabs(t)); }

double Integrator::sample_time(std::size_t group) const {
  const auto& sampled = system_.sample_groups()[group];
  return sampled.offset + static_cast<double>(next_sample_[group]) * sampled.period;
}

void Integrator::check(int flag, const char* call) {
  if (flag < 0) fail(flag, call);
}

double Integrator::time_resolution(double t) {
  return std::numeric_limits<double>::epsilon() * std::fabs(t);
}

void Integrator::check_time_resolution() const {
  const double latest = std::max(std::fabs(settings_.t_start), std::fabs(settings_.t_end));
  if (settings_.output_interval > 1e3 * time_resolution(latest)) return;
  throw SimulationError(fmt::format(
      "simulation cannot start: near t = {:.6g} s a double resolves time only to about {:.3g} "
      "s, and the output interval ({:.3g} s) is not far above that\nhint: start the run "
      "nearer t = 0 (t_start), or record less often",
      latest, time_resolution(latest), settings_.output_interval));
}

// Settling, consistent values and modes at t0: what both a run and start_state() begin with.
void Integrator::start(double t0) {
  if (settings_.start_settled) settle(t0);
  make_consistent(t0 + settings_.output_interval);
  if (system_.initialize_modes(t0, y_data(), yp_data())) {
    restart(t0, t0 + settings_.output_interval);
  }
  if (settings_.start_settled) {
    range_checks_.report_rest_at_limits(t0, y_data(), yp_data());
  }
}

// Applies a discrete change at t (`change` fires events or runs samples and says whether
// it ran anything), restarts the solver, and then switches every mode that the new
// state contradicts: a zero-crossing function left positive (see
// Component::zero_crossings) fires at once, and the solver restarts again, until none
// is. IDA compares signs only from a restart on, so without this a tyre whose road
// stepped away from it at a sample hit would never lift off. A sample hit after which
// every sampled component holds what it held changes nothing the DAE sees: no restart.
template <class Change>
void Integrator::discrete_change(double t, double t_next, Stop stop, Change&& change) {
  const std::vector<double> modes_before = system_.modes();
  if (!change()) return;
  if (stop == Stop::kStopTime && !time_event_due_ && system_.modes() == modes_before) return;
  restart(t, t_next);
  make_modes_consistent(t, t_next);
}

void Integrator::make_modes_consistent(double t, double t_next) {
  const int n = system_.num_zero_crossings();
  if (n == 0) return;
  std::vector<double> g(n);
  std::vector<int> crossed(n);
  for (int round = 0;; ++round) {
    system_.zero_crossings(t, y_data(), yp_data(), g.data());
    bool any = false;
    for (int i = 0; i < n; ++i) {
      crossed[i] = g[i] > 0.0 ? 1 : 0;
      any = any || crossed[i] != 0;
    }
    if (!any) return;
    if (round >= kMaxEventsAtOneInstant) fail_chattering(t, crossed);
    system_.handle_zero_crossings(t, y_data(), yp_data(), crossed.data());
    statistics_.zero_crossing_events += std::count(crossed.begin(), crossed.end(), 1);
    restart(t, t_next);
    check_limits(data_, t);
  }
}

void Integrator::count_event_at(double t, const std::vector<int>& found) {
  if (same_time(t, last_event_time_)) {
    if (++events_at_instant_ > kMaxEventsAtOneInstant) fail_chattering(t, found);
  } else {
    events_at_instant_ = 0;
    last_event_time_ = t;
  }
}

// Runs the sampled components due at t, rank by rank (System::sample_rank): before a
// rank runs, the signals are made consistent with what the ranks before it output.
bool Integrator::fire_samples(double t) {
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
        first == due.begin() ? y_data() : system_.with_signals_refreshed(t, y_data(), yp_data());
    system_.run_samples(std::vector<int>(first, last), t, state, yp_data());
    first = last;
  }
  return true;
}

// A damped pseudo-transient at frozen time t0 until the mechanical velocities have died
// out (Amesim's "stabilizing run"): the model settles on its springs, hydraulic circuits
// keep their fluid, and the run then restarts from that state at t0.
void Integrator::settle(double t0) {
  system_.set_settling(true, t0, settings_.settle_damping);
  if (system_.num_zero_crossings() > 0) check(IDARootInit(ida_.get(), 0, nullptr), "IDARootInit");
  make_consistent(t0 + 1e-3);
  const double step = settings_.settle_time / 100.0;
  for (int chunk = 1; chunk <= 100; ++chunk) {
    sunrealtype reached = t0;
    const int flag =
        IDASolve(ida_.get(), t0 + chunk * step, &reached, y_.get(), yp_.get(), IDA_NORMAL);
    if (flag < 0) fail(flag, "settling (start: settle)");
    double fastest = 0.0;
    for (int var : system_.damped_velocities()) {
      fastest = std::max(fastest, std::fabs(y_data()[var] - system_.start_y()[var]));
    }
    if (fastest < 1e-9) break;
  }
  for (int var : system_.damped_velocities()) y_data()[var] = system_.start_y()[var];
  system_.set_settling(false);
  if (system_.num_zero_crossings() > 0) init_roots();
  collect_statistics();
  check(IDAReInit(ida_.get(), t0, y_.get(), yp_.get()), "IDAReInit");
}

// Root finding on every zero crossing, for rises only: a falling function moves further
// into its mode (see Component::zero_crossings).
void Integrator::init_roots() {
  check(IDARootInit(ida_.get(), system_.num_zero_crossings(), zero_crossing_callback),
        "IDARootInit");
  std::vector<int> rising(system_.num_zero_crossings(), 1);
  check(IDASetRootDirection(ida_.get(), rising.data()), "IDASetRootDirection");
}

// IDACalcIC iterates with a step of 1/1000 of the look-ahead to t_next: from a far
// output time (hours of run, a 1e7 s interval) that step would dwarf the model's own time
// scales and the iteration diverge, so the look-ahead is at most 1 s.
void Integrator::make_consistent(double t_next) {
  sunrealtype t_now = settings_.t_start;
  IDAGetCurrentTime(ida_.get(), &t_now);
  const int flag = IDACalcIC(ida_.get(), IDA_YA_YDP_INIT, std::min(t_next, t_now + 1.0));
  if (flag < 0) fail(flag, "initial conditions");
  check(IDAGetConsistentIC(ida_.get(), y_.get(), yp_.get()), "IDAGetConsistentIC");
}

void Integrator::restart(double t, double t_next) {
  collect_statistics();  // IDAReInit zeroes IDA's counters
  // The first step after a restart: a tenth of the last one, rather than IDA's guess from
  // the distance to the next output (a thousandth of it: a microsecond at 1 ms outputs,
  // then many steps to grow back). The step the model took just before is the better
  // measure of its time scale; the tenth leaves room for the discontinuity.
  sunrealtype last = 0.0;
  if (settings_.initial_step <= 0.0 && IDAGetLastStep(ida_.get(), &last) == IDA_SUCCESS &&
      last > 0.0)
    check(IDASetInitStep(ida_.get(), 0.1 * last), "IDASetInitStep");
  check(IDAReInit(ida_.get(), t, y_.get(), yp_.get()), "IDAReInit");
  ++statistics_.restarts;
  make_consistent(t_next);
}

void Integrator::record(OutputSink& sink, double t, N_Vector y, N_Vector yp) {
  steps_since_output_ = 0;
  outputs_.resize(system_.model().outputs.size());
  system_.outputs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), outputs_.data());
  sink.record(t, outputs_);
}

void Integrator::collect_statistics() {
  statistics_.nonzeros = system_.nonzeros();
  statistics_.nonzeros_ever_nonzero = data_.ever_nonzero.count();
  long value = 0;
  IDAGetNumSteps(ida_.get(), &value);
  statistics_.steps += value;
  IDAGetNumResEvals(ida_.get(), &value);
  statistics_.residual_evaluations += value;
  IDAGetNumJacEvals(ida_.get(), &value);
  statistics_.jacobian_evaluations += value;
  IDAGetNumNonlinSolvIters(ida_.get(), &value);
  statistics_.nonlinear_iterations += value;
  IDAGetNumErrTestFails(ida_.get(), &value);
  statistics_.error_test_failures += value;
  IDAGetNumNonlinSolvConvFails(ida_.get(), &value);
  statistics_.convergence_failures += value;
}

}  // namespace solvers_detail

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
    solvers_detail::Integrator integrator(system, settings, monitor);
    return integrator.run(sink);
  } catch (const ComponentError& error) {
    // Thrown outside IDA's callbacks: at a sample hit, an event, an output.
    throw SimulationError(fmt::format("simulation failed: {}", error.what()));
  }
}

void start_state(System& system, const SimulationSettings& settings, std::vector<double>& y,
                 std::vector<double>& yp) {
  try {
    solvers_detail::Integrator integrator(system, settings, nullptr);
    integrator.start_state(y, yp);
  } catch (const ComponentError& error) {
    throw SimulationError(fmt::format("simulation failed: {}", error.what()));
  }
}

}  // namespace hpsim
