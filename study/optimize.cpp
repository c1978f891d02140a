// `hpsim optimize`: NLopt tunes an optimization study's variables. Each evaluation is one
// case folder per robust repeat, named from the variables' values, run by the study's case
// runner (run_case) on a pool of worker threads; the objective and constraints are read
// back from the folders, so a run that reuses them (--resume, another MPI rank's) sees the
// very numbers a fresh one does and NLopt takes the same path to the same optimum.
#include "study/optimize.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <mutex>
#include <nlopt.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "framework/core/interruption.hpp"
#include "framework/io/csv_table.hpp"
#include "framework/io/output_file.hpp"
#include "study/mpi_job.hpp"
#include "study/study.hpp"
#include "study/study_detail.hpp"
#include "study/worker_threads.hpp"

namespace hpsim {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Threads that run jobs in the order they are given; the destructor waits for the queue.
class WorkerPool {
 public:
  explicit WorkerPool(int threads) {
    for (int t = 0; t < threads; ++t) {
      try {
        threads_.emplace_back([this] { work(); });
      } catch (const std::system_error&) {
        // The system gives no more threads: those started do the work.
        if (threads_.empty()) throw;
        break;
      }
    }
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  ~WorkerPool() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    for (std::thread& thread : threads_) thread.join();
  }
  void submit(std::function<void()> job) {
    {
      const std::lock_guard lock(mutex_);
      jobs_.push_back(std::move(job));
    }
    ready_.notify_one();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      job();
    }
  }

  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

// One case of an evaluation, as its folder holds it.
struct CaseOutcome {
  CaseResult result;
  double seconds = kNaN;  // wall time of its run (wall_time.txt), NaN when not recorded
  std::string source;     // run, kept (--resume), again (met before in this process)
};

// Which finished case folders count: none (every case runs again), the complete ones
// (--resume), or only they (another MPI rank's cases, read back).
enum class Reuse { kNone, kComplete, kRequired };

const char* const kWallTimeFile = "wall_time.txt";

std::optional<double> read_wall_time(const std::filesystem::path& folder) {
  std::ifstream in(folder / kWallTimeFile);
  double seconds = 0.0;
  if (in >> seconds) return seconds;
  return std::nullopt;
}

// Each case once per process: the first to ask runs it (or reads it back) on the pool, the
// others wait for that and get it as "again".
class CaseCache {
 public:
  CaseCache(const Study& study, std::string directory, Reuse reuse, WorkerPool& pool)
      : study_(study), directory_(std::move(directory)), reuse_(reuse), pool_(pool) {}

  std::shared_future<CaseOutcome> get(const StudyCase& study_case) {
    std::shared_ptr<std::promise<CaseOutcome>> promise;
    {
      const std::lock_guard lock(mutex_);
      const auto found = cases_.find(study_case.name);
      if (found != cases_.end()) return again(found->second);
      promise = std::make_shared<std::promise<CaseOutcome>>();
      cases_.emplace(study_case.name, promise->get_future().share());
    }
    pool_.submit([this, study_case, promise] {
      try {
        promise->set_value(produce(study_case));
      } catch (...) {
        promise->set_exception(std::current_exception());
      }
    });
    const std::lock_guard lock(mutex_);
    return cases_.at(study_case.name);
  }

 private:
  // The same outcome, marked as met before.
  static std::shared_future<CaseOutcome> again(const std::shared_future<CaseOutcome>& first) {
    return std::async(std::launch::deferred,
                      [first] {
                        CaseOutcome outcome = first.get();
                        outcome.source = "again";
                        outcome.seconds = 0.0;  // it cost nothing this time
                        return outcome;
                      })
        .share();
  }

  CaseOutcome produce(const StudyCase& study_case) const {
    throw_if_interrupted("between cases");
    const std::filesystem::path folder = case_folder(directory_, study_case);
    // What a killed run left half-written is never a result.
    remove_output_temporaries(folder.string());
    CaseOutcome outcome;
    if (reuse_ != Reuse::kNone) {
      std::optional<CaseResult> previous = read_case(study_, study_case, directory_);
      if (previous && previous->ok) {
        outcome.result = std::move(*previous);
        outcome.seconds = read_wall_time(folder).value_or(kNaN);
        outcome.source = "kept";
        return outcome;
      }
      if (reuse_ == Reuse::kRequired) {
        throw std::runtime_error(
            fmt::format("case {} has no complete result ({}), though its rank finished",
                        folder.string(), previous ? previous->error : "not run"));
      }
    }
    const auto start = Clock::now();
    const CaseResult ran = run_case(study_, study_case, directory_);
    outcome.seconds = seconds_since(start);
    outcome.source = "run";
    if (ran.ok) {
      write_file_atomically((folder / kWallTimeFile).string(),
                            fmt::format("{:.3f}\n", outcome.seconds));
    }
    // The values as the folder holds them (10 significant digits): what a reuse would read.
    std::optional<CaseResult> written = read_case(study_, study_case, directory_);
    outcome.result = written && !written->damaged ? std::move(*written) : ran;
    return outcome;
  }

  const Study& study_;
  const std::string directory_;
  const Reuse reuse_;
  WorkerPool& pool_;
  std::mutex mutex_;
  std::map<std::string, std::shared_future<CaseOutcome>> cases_;
};

// One point of the design space, evaluated: its cases' metrics averaged over the robust
// repeats.
struct Evaluation {
  std::size_t run = 0;             // the local optimization (0-based)
  std::size_t index = 0;           // within it, from 1
  std::vector<std::string> texts;  // each variable's `--set` value
  std::string case_name;           // the cases' folders: this, then the repeat suffix
  bool ok = false;
  std::string error;
  std::vector<double> metrics;      // per study metric, mean over the repeats
  std::vector<double> constraints;  // per constraint: (value - limit) / |limit|, > 0 violated
  double violation = kNaN;          // the largest, 0 when all hold
  bool feasible = false;
  double seconds = 0.0;
  std::string source;

  double objective(const Optimization& optimization) const {
    return ok ? metrics[optimization.objective] : kNaN;
  }
};

// 64-bit FNV-1a: a case folder's name from the overrides that make the case.
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

// The first `count` primes: the bases of a Halton sequence.
std::vector<int> primes(std::size_t count) {
  std::vector<int> found;
  for (int n = 2; found.size() < count; ++n) {
    if (std::none_of(found.begin(), found.end(), [n](int p) { return n % p == 0; }))
      found.push_back(n);
  }
  return found;
}

// Element `index` (from 1) of the Halton sequence in base `base`: spread over (0, 1).
double halton(std::size_t index, int base) {
  double value = 0.0, fraction = 1.0;
  for (std::size_t i = index; i > 0; i /= static_cast<std::size_t>(base)) {
    fraction /= base;
    value += fraction * static_cast<double>(i % static_cast<std::size_t>(base));
  }
  return value;
}

// A local optimization: one combination of the enumerated values, one start.
struct LocalRun {
  std::size_t index = 0;
  std::vector<std::size_t> choice;  // per enumerated variable, the index of its value
  int start = 0;                    // 0: the study's start; k: the k-th Halton point
  std::vector<double> start_u;      // the continuous variables' start, scaled to [0, 1]
  std::vector<Evaluation> evaluations;
  std::string result;  // how NLopt ended: XTOL_REACHED, MAXEVAL_REACHED, ...
};

class Optimizer {
 public:
  Optimizer(const Study& study, const OptimizeOptions& options, std::string directory, int rank)
      : study_(study),
        opt_(study.optimization),
        options_(options),
        directory_(std::move(directory)),
        rank_(rank) {
    for (std::size_t v = 0; v < opt_.variables.size(); ++v) {
      (opt_.variables[v].continuous() ? continuous_ : enumerated_).push_back(v);
    }
    plan_runs();
  }

  std::vector<LocalRun>& runs() { return runs_; }

  // The runs of this rank (every size-th), their cases `jobs` at a time, and (rank 0) the
  // baseline beside them. Returns the baseline's evaluation (rank 0).
  Evaluation run(int jobs, int ranks, bool resume) {
    WorkerPool pool(jobs);
    CaseCache cache(study_, directory_, resume ? Reuse::kComplete : Reuse::kNone, pool);
    std::vector<std::size_t> mine;
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      if (static_cast<int>(r % ranks) == rank_) mine.push_back(r);
    }
    std::size_t total_budget = 0;
    for (std::size_t r : mine) total_budget += budget_of(runs_[r]);
    budget_ = total_budget;
    runs_total_ = mine.size();
    std::optional<std::future<Evaluation>> baseline;
    if (rank_ == 0) {
      // Beside the runs: its cases go to the pool with theirs.
      baseline = std::async(std::launch::async, [this, &cache] {
        return evaluate(cache, study_.variants.front().overrides, Study::kBaselineCase, {});
      });
    }
    drive(mine, std::max(1, std::min<int>(jobs, static_cast<int>(mine.size()))), cache);
    Evaluation base;
    if (baseline) base = baseline->get();
    return base;
  }

  // Rank 0, after every rank finished: the runs of the others, replayed from the folders.
  void read_others(int ranks) {
    WorkerPool pool(1);
    CaseCache cache(study_, directory_, Reuse::kRequired, pool);
    std::vector<std::size_t> others;
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      if (static_cast<int>(r % ranks) != 0) others.push_back(r);
    }
    for (std::size_t r : others) optimize(runs_[r], cache);
  }

  // A line of its own (through on_message), serialized with the progress reports.
  void say(const std::string& text) {
    const std::lock_guard lock(report_mutex_);
    const std::string line = (rank_ > 0 ? fmt::format("rank {}: ", rank_) : "") + text;
    if (options_.on_message) {
      options_.on_message(line);
    } else {
      std::cerr << line << "\n";
    }
  }
  void report() {
    const std::lock_guard lock(report_mutex_);
    if (!options_.on_progress) return;
    OptimizeProgress progress;
    progress.evaluations = evaluations_done_;
    progress.budget = budget_;
    progress.runs_done = runs_done_;
    progress.runs = runs_total_;
    progress.best = best_;
    progress.unit = objective_unit_;
    progress.elapsed = seconds_since(start_);
    progress.rank = rank_;
    if (evaluations_run_ > 0 && budget_ >= evaluations_done_) {
      progress.eta = progress.elapsed / static_cast<double>(evaluations_run_) *
                     static_cast<double>(budget_ - evaluations_done_);
    }
    options_.on_progress(progress);
  }

 private:
  std::size_t budget_of(const LocalRun&) const {
    return continuous_.empty() ? 1 : static_cast<std::size_t>(opt_.max_evaluations);
  }

  // Every combination of the enumerated values, each with `multistart` starts.
  void plan_runs() {
    std::size_t combinations = 1;
    for (std::size_t v : enumerated_) combinations *= opt_.variables[v].values.size();
    const std::vector<int> bases = primes(continuous_.size());
    for (std::size_t c = 0; c < combinations; ++c) {
      std::vector<std::size_t> choice;
      std::size_t rest = c;
      for (auto it = enumerated_.rbegin(); it != enumerated_.rend(); ++it) {
        const std::size_t count = opt_.variables[*it].values.size();
        choice.insert(choice.begin(), rest % count);
        rest /= count;
      }
      for (int s = 0; s < opt_.multistart; ++s) {
        LocalRun run;
        run.index = runs_.size();
        run.choice = choice;
        run.start = s;
        for (std::size_t k = 0; k < continuous_.size(); ++k) {
          const DesignVariable& variable = opt_.variables[continuous_[k]];
          run.start_u.push_back(s == 0 ? scaled(variable, variable.start)
                                       : halton(static_cast<std::size_t>(s), bases[k]));
        }
        runs_.push_back(std::move(run));
      }
    }
  }

  static double scaled(const DesignVariable& variable, double si) {
    const double u = variable.log_scale
                         ? std::log(si / variable.min) / std::log(variable.max / variable.min)
                         : (si - variable.min) / (variable.max - variable.min);
    return std::clamp(u, 0.0, 1.0);
  }
  static double unscaled(const DesignVariable& variable, double u) {
    u = std::clamp(u, 0.0, 1.0);
    if (u == 0.0) return variable.min;
    if (u == 1.0) return variable.max;
    return variable.log_scale ? variable.min * std::exp(u * std::log(variable.max / variable.min))
                              : variable.min + u * (variable.max - variable.min);
  }

  // Up to `threads` drivers take the runs in turn; this thread reports the progress a few
  // times a second meanwhile.
  void drive(const std::vector<std::size_t>& mine, int threads, CaseCache& cache) {
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex mutex;
    auto driver = [&] {
      for (std::size_t i; (i = next++) < mine.size();) {
        try {
          optimize(runs_[mine[i]], cache);
          finish(runs_[mine[i]]);
        } catch (...) {
          const std::lock_guard lock(mutex);
          if (!failure) failure = std::current_exception();
          next = mine.size();  // start no further run
        }
      }
    };
    study_detail::run_on_threads(threads, driver, [this] { report(); });
    if (failure) std::rethrow_exception(failure);
  }

  void finish(const LocalRun& run) {
    std::size_t best = 0;
    for (std::size_t e = 0; e < run.evaluations.size(); ++e) {
      if (better(run.evaluations[e], best == 0 ? nullptr : &run.evaluations[best - 1]))
        best = e + 1;
    }
    {
      const std::lock_guard lock(report_mutex_);
      ++runs_done_;
    }
    if (options_.quiet) return;
    say(fmt::format(
        "run {}/{} ({}) done: {} evaluations, {}; NLopt: {}", run.index + 1, runs_.size(),
        describe(run), run.evaluations.size(),
        best == 0 ? std::string("none feasible")
                  : fmt::format("best feasible {} = {:.6g} {}", study_.metrics[opt_.objective].name,
                                run.evaluations[best - 1].objective(opt_), objective_unit_),
        run.result));
  }

 public:
  // "start 2, damper=b": what sets a run apart.
  std::string describe(const LocalRun& run) const {
    std::string text = run.start == 0 ? "the study's start" : fmt::format("start {}", run.start);
    for (std::size_t k = 0; k < enumerated_.size(); ++k) {
      const DesignVariable& variable = opt_.variables[enumerated_[k]];
      text += fmt::format(", {}={}", variable.name, variable.values[run.choice[k]]);
    }
    return text;
  }

  // `candidate` better than `best` (nullptr: none yet): feasible, and a better objective.
  bool better(const Evaluation& candidate, const Evaluation* best) const {
    if (!candidate.feasible) return false;
    if (best == nullptr) return true;
    const double a = candidate.objective(opt_), b = best->objective(opt_);
    return opt_.maximize ? a > b : a < b;
  }

 private:
  // Evaluates the design `texts` (with the run's enumerated values among them).
  Evaluation evaluate(CaseCache& cache, const Overrides& overrides, const std::string& name,
                      std::vector<std::string> texts) {
    Evaluation evaluation;
    evaluation.texts = std::move(texts);
    evaluation.case_name = name;
    const int repeats =
        study_.repeats.first.empty() ? 1 : static_cast<int>(study_.repeats.second.size());
    std::vector<std::shared_future<CaseOutcome>> outcomes;
    for (int r = 0; r < repeats; ++r) {
      StudyCase study_case;
      study_case.name = name + study_detail::repeat_suffix(study_, r);
      study_case.repeat = r;
      study_case.overrides = overrides;
      if (!study_.repeats.first.empty()) {
        study_case.overrides.emplace_back(study_.repeats.first, study_.repeats.second[r]);
      }
      outcomes.push_back(cache.get(study_case));
    }
    evaluation.ok = true;
    evaluation.metrics.assign(study_.metrics.size(), 0.0);
    std::vector<std::string> sources;
    for (int r = 0; r < repeats; ++r) {
      const CaseOutcome outcome = outcomes[r].get();
      evaluation.seconds += outcome.seconds;
      if (std::find(sources.begin(), sources.end(), outcome.source) == sources.end())
        sources.push_back(outcome.source);
      if (!outcome.result.ok) {
        if (evaluation.ok) {
          evaluation.error = fmt::format(
              "case {}{}: {}", name, study_detail::repeat_suffix(study_, r), outcome.result.error);
        }
        evaluation.ok = false;
        continue;
      }
      {
        const std::lock_guard lock(report_mutex_);
        if (objective_unit_.empty()) {
          units_ = outcome.result.units;
          objective_unit_ = units_[opt_.objective];
        }
      }
      for (std::size_t m = 0; m < evaluation.metrics.size(); ++m)
        evaluation.metrics[m] += outcome.result.values[m] / repeats;
    }
    evaluation.source = fmt::format("{}", fmt::join(sources, "+"));
    if (evaluation.ok) {
      evaluation.violation = 0.0;
      for (const DesignConstraint& constraint : opt_.constraints) {
        const double value = evaluation.metrics[constraint.metric];
        const double excess =
            (constraint.upper ? value - constraint.limit : constraint.limit - value) /
            std::max(std::fabs(constraint.limit), 1e-300);
        evaluation.constraints.push_back(excess);
        evaluation.violation = std::max(evaluation.violation, excess);
      }
      evaluation.feasible = evaluation.violation <= opt_.constraint_tolerance;
    } else {
      evaluation.metrics.assign(study_.metrics.size(), kNaN);
      evaluation.constraints.assign(opt_.constraints.size(), kNaN);
    }
    return evaluation;
  }

  // The design at the scaled point `u` of `run`, as `--set` values per variable.
  std::vector<std::string> design(const LocalRun& run, const double* u) const {
    std::vector<std::string> texts(opt_.variables.size());
    for (std::size_t k = 0; k < continuous_.size(); ++k) {
      const DesignVariable& variable = opt_.variables[continuous_[k]];
      texts[continuous_[k]] = variable.text(unscaled(variable, u[k]));
    }
    for (std::size_t k = 0; k < enumerated_.size(); ++k) {
      texts[enumerated_[k]] = opt_.variables[enumerated_[k]].values[run.choice[k]];
    }
    return texts;
  }

  // NLopt's view of one run: evaluations by scaled point, the worst objective so far (what
  // a failed evaluation returns), and an error to rethrow once NLopt has returned.
  struct RunState {
    Optimizer* optimizer;
    LocalRun* run;
    CaseCache* cache;
    std::vector<std::vector<double>> points;  // per evaluation
    double worst = -std::numeric_limits<double>::infinity();
    std::exception_ptr error;
  };

  // The evaluation at `u`: the one met before at exactly this point, or a new one.
  const Evaluation& evaluation_at(RunState& state, const double* u) {
    const std::vector<double> point(u, u + continuous_.size());
    for (std::size_t e = 0; e < state.points.size(); ++e) {
      if (state.points[e] == point) return state.run->evaluations[e];
    }
    std::vector<std::string> texts = design(*state.run, u);
    Overrides overrides = study_.variants.front().overrides;
    std::string key;
    for (std::size_t v = 0; v < texts.size(); ++v) {
      for (const std::string& parameter : opt_.variables[v].parameters)
        overrides.emplace_back(parameter, texts[v]);
    }
    for (const auto& [parameter, value] : overrides) key += parameter + "=" + value + "\n";
    Evaluation evaluation =
        evaluate(*state.cache, overrides, fmt::format("x_{:016x}", fnv1a(key)), std::move(texts));
    evaluation.run = state.run->index;
    evaluation.index = state.run->evaluations.size() + 1;
    if (!evaluation.ok) {
      say(fmt::format("run {}, evaluation {} failed (infeasible): {}", state.run->index + 1,
                      evaluation.index, evaluation.error));
    }
    {
      const std::lock_guard lock(report_mutex_);
      ++evaluations_done_;
      if (evaluation.source.find("run") != std::string::npos) ++evaluations_run_;
      if (evaluation.feasible) {
        const double value = evaluation.objective(opt_);
        if (std::isnan(best_) || (opt_.maximize ? value > best_ : value < best_)) best_ = value;
      }
    }
    state.points.push_back(point);
    state.run->evaluations.push_back(std::move(evaluation));
    report();
    return state.run->evaluations.back();
  }

  static double objective_callback(unsigned, const double* u, double*, void* data) {
    RunState& state = *static_cast<RunState*>(data);
    try {
      const Evaluation& evaluation = state.optimizer->evaluation_at(state, u);
      if (!evaluation.ok) {
        // Infeasible, and no better than anything met: NLopt turns away from it.
        if (std::isinf(state.worst)) {
          throw std::runtime_error(
              fmt::format("the first evaluation failed: {}", evaluation.error));
        }
        return state.worst;
      }
      const double value = evaluation.objective(state.optimizer->opt_);
      const double minimized = state.optimizer->opt_.maximize ? -value : value;
      state.worst = std::max(state.worst, minimized);
      return minimized;
    } catch (...) {
      state.error = std::current_exception();
      throw nlopt::forced_stop();
    }
  }

  static void constraints_callback(unsigned count, double* result, unsigned, const double* u,
                                   double*, void* data) {
    RunState& state = *static_cast<RunState*>(data);
    try {
      const Evaluation& evaluation = state.optimizer->evaluation_at(state, u);
      for (unsigned c = 0; c < count; ++c)
        result[c] = evaluation.ok ? evaluation.constraints[c] : 1.0;
    } catch (...) {
      state.error = std::current_exception();
      throw nlopt::forced_stop();
    }
  }

  static nlopt::algorithm algorithm_of(const std::string& name) {
    const study_detail::NloptAlgorithm* found = study_detail::find_nlopt_algorithm(name);
    return static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(found->nlopt_name.c_str()));
  }

  void optimize(LocalRun& run, CaseCache& cache) {
    run.evaluations.clear();
    RunState state{this, &run, &cache, {}, -std::numeric_limits<double>::infinity(), nullptr};
    const unsigned n = static_cast<unsigned>(continuous_.size());
    if (n == 0) {
      (void)evaluation_at(state, nullptr);
      run.result = "ENUMERATED";
      return;
    }
    const study_detail::NloptAlgorithm& info = *study_detail::find_nlopt_algorithm(opt_.algorithm);
    // Thread-local in NLopt: each run draws its own sequence, whatever runs beside it.
    if (info.stochastic || opt_.local_algorithm == "praxis")
      nlopt::srand(opt_.seed + static_cast<unsigned>(run.start));
    nlopt::opt solver(algorithm_of(opt_.algorithm), n);
    solver.set_lower_bounds(std::vector<double>(n, 0.0));
    solver.set_upper_bounds(std::vector<double>(n, 1.0));
    solver.set_maxeval(opt_.max_evaluations);
    solver.set_xtol_rel(opt_.xtol_rel);
    if (opt_.ftol_rel > 0.0) solver.set_ftol_rel(opt_.ftol_rel);
    if (!info.global) solver.set_initial_step(opt_.initial_step);
    if (!opt_.local_algorithm.empty()) {
      nlopt::opt local(algorithm_of(opt_.local_algorithm), n);
      local.set_xtol_rel(opt_.xtol_rel);
      if (opt_.ftol_rel > 0.0) local.set_ftol_rel(opt_.ftol_rel);
      local.set_initial_step(opt_.initial_step);
      solver.set_local_optimizer(local);
    }
    solver.set_min_objective(objective_callback, &state);
    if (!opt_.constraints.empty()) {
      solver.add_inequality_mconstraint(
          constraints_callback, &state,
          std::vector<double>(opt_.constraints.size(), opt_.constraint_tolerance));
    }
    std::vector<double> u = run.start_u;
    double value = 0.0;
    try {
      solver.optimize(u, value);
      run.result = nlopt_result_to_string(static_cast<nlopt_result>(solver.last_optimize_result()));
    } catch (const std::exception&) {
      // NLopt's own stops (round-off, forced) end the run; its evaluations count.
      run.result = nlopt_result_to_string(static_cast<nlopt_result>(solver.last_optimize_result()));
    }
    if (state.error) {
      try {
        std::rethrow_exception(state.error);
      } catch (const InterruptedError&) {
        throw;
      } catch (const std::exception& error) {
        // Not a failed case (those are infeasible points) but a run that cannot go on.
        run.result = fmt::format("STOPPED ({})", error.what());
      }
    }
  }

  const Study& study_;
  const Optimization& opt_;
  const OptimizeOptions& options_;
  const std::string directory_;
  const int rank_;
  std::vector<std::size_t> continuous_, enumerated_;  // indices into opt_.variables
  std::vector<LocalRun> runs_;
  std::mutex report_mutex_;
  std::size_t evaluations_done_ = 0, evaluations_run_ = 0, budget_ = 0;
  std::size_t runs_done_ = 0, runs_total_ = 0;
  double best_ = kNaN;
  std::string objective_unit_;

 public:
  std::vector<std::string> units_;  // per metric, from the first complete case

 private:
  Clock::time_point start_ = Clock::now();
};

// A YAML scalar that reads back as `text`.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// The number of a `--set` text in the variable's unit ("1.5 MPa" -> 1.5); NaN for a word.
double number_of(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  return end == text.c_str() ? kNaN : value;
}

std::string cell(double value) {
  return std::isnan(value) ? "" : study_detail::format_value(value);
}

struct Results {
  std::vector<const Evaluation*> history;  // in run order
  const Evaluation* best = nullptr;
  std::size_t best_number = 0;  // its row in history.csv, from 1
};

Results collect(const Optimizer& optimizer, const std::vector<LocalRun>& runs) {
  Results results;
  for (const LocalRun& run : runs) {
    for (const Evaluation& evaluation : run.evaluations) {
      results.history.push_back(&evaluation);
      if (optimizer.better(evaluation, results.best)) {
        results.best = &evaluation;
        results.best_number = results.history.size();
      }
    }
  }
  return results;
}

void write_history(const Study& study, const Optimizer& optimizer,
                   const std::vector<LocalRun>& runs, const std::vector<std::string>& units,
                   const std::filesystem::path& directory) {
  const Optimization& opt = study.optimization;
  std::string csv = "evaluation,run,start";
  std::string units_csv = "name,unit\nevaluation,1\nrun,1\nstart,1\n";
  for (const DesignVariable& variable : opt.variables) {
    csv += "," + variable.name;
    units_csv += fmt::format("{},{}\n", variable.name,
                             csv_field(variable.unit.empty() ? "1" : variable.unit));
  }
  for (std::size_t m = 0; m < study.metrics.size(); ++m) {
    csv += "," + study.metrics[m].name;
    units_csv +=
        fmt::format("{},{}\n", study.metrics[m].name, csv_field(m < units.size() ? units[m] : ""));
  }
  csv += ",objective,violation,feasible,best_so_far,wall_time,source,case\n";
  const std::string objective_unit =
      csv_field(opt.objective < units.size() ? units[opt.objective] : "");
  units_csv += fmt::format("objective,{}\nviolation,1\nbest_so_far,{}\nwall_time,s\n",
                           objective_unit, objective_unit);
  std::size_t number = 0;
  for (const LocalRun& run : runs) {
    const Evaluation* best = nullptr;
    for (const Evaluation& evaluation : run.evaluations) {
      if (optimizer.better(evaluation, best)) best = &evaluation;
      csv += fmt::format("{},{},{}", ++number, run.index + 1, run.start);
      for (std::size_t v = 0; v < opt.variables.size(); ++v) {
        csv += ',';
        csv += opt.variables[v].continuous() ? cell(number_of(evaluation.texts[v]))
                                             : csv_field(evaluation.texts[v]);
      }
      for (double value : evaluation.metrics) csv += fmt::format(",{}", cell(value));
      csv += fmt::format(
          ",{},{},{},{},{},{},{}\n", cell(evaluation.objective(opt)), cell(evaluation.violation),
          evaluation.ok ? (evaluation.feasible ? "yes" : "no") : "failed",
          best == nullptr ? "" : cell(best->objective(opt)),
          std::isnan(evaluation.seconds) ? "" : fmt::format("{:.3f}", evaluation.seconds),
          evaluation.source, evaluation.case_name);
    }
  }
  // Both written out before either replaces an older one.
  OutputFile history((directory / "history.csv").string());
  OutputFile history_units((directory / "history.units.csv").string());
  history.write(csv);
  history_units.write(units_csv);
  history.finish();
  history_units.finish();
  history.commit();
  history_units.commit();
}

std::string metric_cell(double value, const std::string& unit) {
  return std::isnan(value) ? "n/a" : fmt::format("{:.4g} {}", value, unit == "1" ? "" : unit);
}

std::string percent(double from, double to, bool maximize) {
  if (!std::isfinite(from) || !std::isfinite(to) || from == 0.0) return "n/a";
  const double change = (maximize ? to - from : from - to) / std::fabs(from) * 100.0;
  return fmt::format("{:.2f} %", change);
}

// The constraint's limit as the study file gives it, with its side: "<= 15 mm".
std::string limit_text(const DesignConstraint& constraint) {
  return fmt::format("{} {}", constraint.upper ? "<=" : ">=", constraint.limit_text);
}

std::string summary_markdown(const Study& study, const Optimizer& optimizer,
                             const std::vector<LocalRun>& runs, const Results& results,
                             const Evaluation& baseline, const std::vector<std::string>& units) {
  const Optimization& opt = study.optimization;
  const Evaluation* best = results.best;
  // The optimum's run, or the first when none is feasible.
  const LocalRun* best_run =
      best != nullptr ? &runs[best->run] : (runs.empty() ? nullptr : &runs.front());
  const Evaluation* start = best_run == nullptr || best_run->evaluations.empty()
                                ? nullptr
                                : &best_run->evaluations.front();
  auto unit_of = [&](std::size_t m) { return m < units.size() ? units[m] : std::string(); };
  std::string md = fmt::format("# Optimization {}\n\n", study.name);
  std::vector<std::string> set;
  for (const auto& [name, value] : study.variants.front().overrides)
    set.push_back(name + "=" + value);
  md += fmt::format(
      "Model `{}`{}. {} {} of {} `{}`{}, NLopt `{}`{}, at most {} evaluations per run; {} "
      "evaluations in {} run{} ({} multistart{}).\n\n",
      study.variants.front().model,
      set.empty() ? "" : fmt::format(" with {}", fmt::join(set, ", ")),
      opt.maximize ? "Maximize" : "Minimize", study.metrics[opt.objective].statistic,
      study.metrics[opt.objective].output, study.metrics[opt.objective].name,
      study.repeats.first.empty() ? ""
                                  : fmt::format(", the mean over {} = {}", study.repeats.first,
                                                fmt::join(study.repeats.second, ", ")),
      opt.algorithm, opt.local_algorithm.empty() ? "" : " with local " + opt.local_algorithm,
      opt.max_evaluations, results.history.size(), runs.size(), runs.size() == 1 ? "" : "s",
      opt.multistart, opt.multistart == 1 ? "" : "s");
  if (best == nullptr) {
    md += "**No feasible point was found.**\n\n";
  } else {
    md += fmt::format(
        "Optimum: evaluation {} (run {}, {}), `cases/{}`. {} {} against the baseline (the "
        "model's own values), {} against the run's start.\n\n",
        results.best_number, best->run + 1, optimizer.describe(*best_run), best->case_name,
        study.metrics[opt.objective].name,
        percent(baseline.objective(opt), best->objective(opt), opt.maximize) + " better",
        start == nullptr ? "n/a"
                         : percent(start->objective(opt), best->objective(opt), opt.maximize));
  }
  md += "| | baseline | start | optimum |\n|---|---:|---:|---:|\n";
  for (std::size_t v = 0; v < opt.variables.size(); ++v) {
    const DesignVariable& variable = opt.variables[v];
    md += fmt::format("| {} | {} | {} | {} |\n", variable.name, variable.model_text,
                      start == nullptr ? "n/a" : start->texts[v],
                      best == nullptr ? "n/a" : best->texts[v]);
  }
  for (std::size_t m = 0; m < study.metrics.size(); ++m) {
    md += fmt::format("| {} | {} | {} | {} |\n", study.metrics[m].name,
                      metric_cell(baseline.ok ? baseline.metrics[m] : kNaN, unit_of(m)),
                      metric_cell(start == nullptr ? kNaN : start->metrics[m], unit_of(m)),
                      metric_cell(best == nullptr ? kNaN : best->metrics[m], unit_of(m)));
  }
  if (!baseline.ok) md += fmt::format("\nThe baseline failed: {}\n", baseline.error);
  if (!opt.constraints.empty()) {
    md +=
        "\n## Constraints\n\nActive: within 1 % of the limit at the optimum.\n\n"
        "| constraint | limit | baseline | optimum | active |\n|---|---|---:|---:|---|\n";
    for (std::size_t c = 0; c < opt.constraints.size(); ++c) {
      const DesignConstraint& constraint = opt.constraints[c];
      const std::string unit = unit_of(constraint.metric);
      const bool active = best != nullptr && best->constraints[c] >= -0.01;
      md +=
          fmt::format("| {} | {} | {} | {} | {} |\n", study.metrics[constraint.metric].name,
                      limit_text(constraint),
                      metric_cell(baseline.ok ? baseline.metrics[constraint.metric] : kNaN, unit),
                      metric_cell(best == nullptr ? kNaN : best->metrics[constraint.metric], unit),
                      best == nullptr ? "n/a" : (active ? "yes" : "no"));
    }
    if (baseline.ok) {
      md += fmt::format("\nThe baseline is {} (largest violation {:.3g} % of its limit).\n",
                        baseline.feasible ? "feasible" : "infeasible", 100.0 * baseline.violation);
    }
  }
  md +=
      "\n## Runs\n\n| run | start | evaluations | failed | best feasible | NLopt |\n"
      "|---:|---|---:|---:|---:|---|\n";
  for (const LocalRun& run : runs) {
    const Evaluation* run_best = nullptr;
    std::size_t failed = 0;
    for (const Evaluation& evaluation : run.evaluations) {
      if (optimizer.better(evaluation, run_best)) run_best = &evaluation;
      failed += evaluation.ok ? 0 : 1;
    }
    md += fmt::format(
        "| {} | {} | {} | {} | {} | {} |\n", run.index + 1, optimizer.describe(run),
        run.evaluations.size(), failed,
        metric_cell(run_best == nullptr ? kNaN : run_best->objective(opt), unit_of(opt.objective)),
        run.result);
  }
  return md;
}

std::string best_yaml(const Study& study, const Results& results,
                      const std::vector<std::string>& units) {
  const Optimization& opt = study.optimization;
  const Evaluation& best = *results.best;
  auto unit_of = [&](std::size_t m) {
    return m < units.size() && units[m] != "1" ? " " + units[m] : std::string();
  };
  std::string yaml = fmt::format(
      "# The best feasible point of `hpsim optimize {}`: evaluation {} of history.csv (run {}),\n"
      "# cases/{}.\n# {} = {}{}",
      study.file, results.best_number, best.run + 1, best.case_name,
      study.metrics[opt.objective].name, study_detail::format_value(best.objective(opt)),
      unit_of(opt.objective));
  for (const DesignConstraint& constraint : opt.constraints) {
    yaml += fmt::format("; {} = {}{} ({})", study.metrics[constraint.metric].name,
                        study_detail::format_value(best.metrics[constraint.metric]),
                        unit_of(constraint.metric), limit_text(constraint));
  }
  yaml +=
      ".\n# --set overrides: `hpsim run MODEL --set-file best.yaml`, `hpsim batch STUDY "
      "--set-file best.yaml`.\n";
  if (!study.variants.front().overrides.empty()) yaml += "# The study's set:\n";
  for (const auto& [name, value] : study.variants.front().overrides)
    yaml += fmt::format("{}: {}\n", name, quoted(value));
  yaml += "# The variables:\n";
  for (std::size_t v = 0; v < opt.variables.size(); ++v) {
    for (const std::string& parameter : opt.variables[v].parameters)
      yaml += fmt::format("{}: {}\n", parameter, quoted(best.texts[v]));
  }
  return yaml;
}

}  // namespace

int run_optimize(const OptimizeOptions& options) {
  const study_detail::MpiJob job("");
  Study study = load_study(options.study);
  throw_if_interrupted("while loading the study");
  if (study.kind != StudyKind::kOptimize) {
    throw std::invalid_argument(fmt::format(
        "{} is not an optimization study (no 'kind: optimize'): run it with `hpsim batch`",
        options.study));
  }
  if (options.max_wall > 0.0) study.max_wall = options.max_wall;
  if (options.max_evaluations > 0) study.optimization.max_evaluations = options.max_evaluations;
  study.strict = options.strict;
  const std::string directory =
      options.output_directory.empty() ? study.name + "_results" : options.output_directory;
  create_output_folder((std::filesystem::path(directory) / "cases").string());
  load_variant_plugins(study);
  const int jobs =
      options.jobs > 0
          ? options.jobs
          : (job.size() > 1 ? 1
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  Optimizer optimizer(study, options, directory, job.rank());
  const Evaluation baseline = optimizer.run(jobs, job.size(), options.resume);
  optimizer.report();
  int status = 0;
  job.barrier();
  if (job.rank() == 0) {
    status = study_detail::closing_status([&] {
      if (job.size() > 1) optimizer.read_others(job.size());
      const std::vector<LocalRun>& runs = optimizer.runs();
      const Results results = collect(optimizer, runs);
      const std::filesystem::path folder(directory);
      remove_output_temporaries(directory);
      write_history(study, optimizer, runs, optimizer.units_, folder);
      write_file_atomically(
          (folder / "summary.md").string(),
          summary_markdown(study, optimizer, runs, results, baseline, optimizer.units_));
      const Optimization& opt = study.optimization;
      if (results.best == nullptr) {
        std::error_code ignored;  // none there, or it stays: the summary says why
        std::filesystem::remove(folder / "best.yaml", ignored);
        std::cerr << fmt::format(
            "hpsim: no feasible point in {} evaluations; see {}/summary.md and history.csv\n",
            results.history.size(), directory);
        return 1;
      } else {
        write_file_atomically((folder / "best.yaml").string(),
                              best_yaml(study, results, optimizer.units_));
        if (!options.quiet) {
          const std::string unit =
              opt.objective < optimizer.units_.size() ? optimizer.units_[opt.objective] : "";
          std::cout << fmt::format(
              "{}: {} evaluations in {} run{}; best feasible {} = {:.6g} {} ({} better than the "
              "baseline's {:.6g}) -> {}/best.yaml, {}/history.csv, {}/summary.md\n",
              study.name, results.history.size(), runs.size(), runs.size() == 1 ? "" : "s",
              study.metrics[opt.objective].name, results.best->objective(opt),
              unit == "1" ? "" : unit,
              percent(baseline.objective(opt), results.best->objective(opt), opt.maximize),
              baseline.objective(opt), directory, directory, directory);
        }
      }
      return 0;
    });
  }
  return job.status_of_rank_zero(status);
}

}  // namespace hpsim
