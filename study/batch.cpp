#include "study/batch.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "framework/core/interruption.hpp"
#include "framework/io/output_file.hpp"
#include "framework/netlist/set_file.hpp"
#include "solvers/simulator.hpp"
#include "study/mpi_job.hpp"
#include "study/study.hpp"
#include "study/study_detail.hpp"
#include "study/worker_threads.hpp"

namespace hpsim {

namespace {

// Cases done and failed, reported to the options' callbacks (a few times a second and after
// each case), and the lines about single cases. One lock serializes both callbacks.
class Progress {
 public:
  Progress(const BatchOptions& options, std::size_t total, int rank)
      : options_(options),
        total_(total),
        rank_(rank),
        // Off a terminal nothing redraws a line: each finished case gets one of its own.
        case_lines_(!options.quiet && ::isatty(STDERR_FILENO) == 0) {}

  void finished(const std::string& name, bool ok, bool kept, const std::string& error,
                double seconds) {
    std::lock_guard lock(mutex_);
    ++done_;
    failed_ += ok ? 0 : 1;
    ran_ += kept ? 0 : 1;
    const BatchProgress now = snapshot();
    if (!ok) {
      say(fmt::format("case {} failed: {}", name, error));
    } else if (case_lines_) {
      say(fmt::format("case {}/{} done: {} ({:.2f} s), {} failed, ETA {}", done_, total_, name,
                      seconds, failed_,
                      std::isnan(now.eta) ? std::string("?") : fmt::format("{:.0f} s", now.eta)));
    }
    if (options_.on_progress) options_.on_progress(now);
  }
  // A line of its own about a case.
  void note(const std::string& text) {
    std::lock_guard lock(mutex_);
    say(text);
  }
  // The counts as they are, to the progress callback.
  void report() {
    std::lock_guard lock(mutex_);
    if (options_.on_progress) options_.on_progress(snapshot());
  }
  std::size_t failed() const { return failed_; }

 private:
  using Clock = std::chrono::steady_clock;

  BatchProgress snapshot() const {
    BatchProgress progress;
    progress.done = done_;
    progress.failed = failed_;
    progress.total = total_;
    progress.rank = rank_;
    progress.elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (ran_ > 0) {
      progress.eta =
          progress.elapsed / static_cast<double>(ran_) * static_cast<double>(total_ - done_);
    }
    return progress;
  }
  void say(const std::string& text) const {
    const std::string line = (rank_ > 0 ? fmt::format("rank {}: ", rank_) : "") + text;
    if (options_.on_message) {
      options_.on_message(line);
    } else {
      std::cerr << line << "\n";
    }
  }

  const BatchOptions& options_;
  std::mutex mutex_;
  std::size_t total_, done_ = 0, failed_ = 0, ran_ = 0;
  int rank_;
  bool case_lines_;
  Clock::time_point start_ = Clock::now();
};

// An optimization's cases are the optimizer's to choose.
void refuse_optimization(const Study& study, const std::string& path) {
  if (study.kind == StudyKind::kOptimize) {
    throw std::invalid_argument(
        fmt::format("{} is an optimization study (kind: optimize): run it with `hpsim optimize "
                    "{} -o DIR`",
                    path, path));
  }
}

// One case of a worker: kept (--resume) or run, and reported.
void process_case(const Study& study, const StudyCase& study_case, const std::string& directory,
                  bool resume, Progress& progress, std::atomic<int>& resumed) {
  const auto start = std::chrono::steady_clock::now();
  // What a killed run left half-written is never a result; the case runs again.
  remove_output_temporaries(case_folder(directory, study_case));
  if (resume) {
    // A case whose metrics are complete is kept; a failed or damaged one runs again.
    const std::optional<CaseResult> previous = read_case(study, study_case, directory);
    if (previous && previous->ok) {
      ++resumed;
      progress.finished(study_case.name, true, true, "", 0.0);
      return;
    }
    if (previous && previous->damaged) {
      progress.note(fmt::format("case {}: damaged result ({}); running it again", study_case.name,
                                previous->error));
    }
  }
  const CaseResult result = run_case(study, study_case, directory);
  if (!result.warnings.empty()) {
    progress.note(fmt::format("case {}: warning: {} (cases/{}/warnings.txt)", study_case.name,
                              result.warnings.front(), study_case.name));
  }
  progress.finished(
      study_case.name, result.ok, false, result.error,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace

int run_batch(const BatchOptions& options) {
  const study_detail::MpiJob job("; use --shard k/N instead");
  Study study = load_study(options.study);
  throw_if_interrupted("while loading the study");
  refuse_optimization(study, options.study);
  if (!options.set_file.empty()) {
    const Overrides first = read_set_file(options.set_file);
    for (VariantSpec& variant : study.variants)
      variant.overrides.insert(variant.overrides.begin(), first.begin(), first.end());
  }
  if (options.max_wall > 0.0) study.max_wall = options.max_wall;
  study.strict = options.strict;
  const std::vector<StudyCase> all = study.cases();
  const std::string directory =
      options.output_directory.empty() ? study.name + "_results" : options.output_directory;
  // Before any case runs: a results folder that is a file or read-only fails once, here,
  // not in every case.
  create_output_folder((std::filesystem::path(directory) / "cases").string());
  // Workers load models in parallel; plugins are loaded here, once.
  load_variant_plugins(study);
  // This process's share: every size-th case (rank or shard), in study order.
  const int share_count = options.shard_count > 0 ? options.shard_count : job.size();
  const int share_index = options.shard_count > 0 ? options.shard_index - 1 : job.rank();
  std::vector<const StudyCase*> mine;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % share_count) == share_index) mine.push_back(&all[i]);
  }
  const int jobs =
      options.jobs > 0
          ? options.jobs
          : (job.size() > 1 ? 1
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  Progress progress(options, mine.size(), job.rank());
  std::atomic<std::size_t> next{0};
  std::atomic<int> resumed{0};
  std::exception_ptr interruption;
  std::mutex interruption_mutex;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < mine.size();) {
      try {
        throw_if_interrupted("between cases");
        process_case(study, *mine[i], directory, options.resume, progress, resumed);
      } catch (const InterruptedError&) {
        const std::lock_guard<std::mutex> lock(interruption_mutex);
        if (!interruption) interruption = std::current_exception();
        next = mine.size();  // start no further case
      } catch (const std::exception& error) {
        // Not the model's failure (a stale file that cannot be removed, no memory): still
        // this case's, and the others go on.
        progress.finished(mine[i]->name, false, false, error.what(), 0.0);
      }
    }
  };
  // This thread reports the progress a few times a second until the workers are done.
  study_detail::run_on_threads(std::min<int>(jobs, static_cast<int>(mine.size())), worker,
                               [&] { progress.report(); });
  progress.report();
  // Interrupted: the finished cases stay (`--resume` keeps them), no summary is written.
  if (interruption) std::rethrow_exception(interruption);
  if (resumed > 0 && !options.quiet) {
    std::cout << fmt::format("{} complete cases kept (--resume)\n", resumed.load());
  }

  const long failed = job.sum(static_cast<long>(progress.failed()));
  int status = failed == 0 ? 0 : 1;
  if (options.shard_count > 0) {
    if (!options.quiet || failed > 0)
      std::cout << fmt::format(
          "shard {}/{}: {} cases in {}, {} failed; combine the shards with "
          "`hpsim merge {} DIR...`\n",
          options.shard_index, options.shard_count, mine.size(), directory, failed, options.study);
  } else if (job.rank() == 0) {
    status = study_detail::closing_status([&] {
      remove_output_temporaries(directory);
      const int missing = write_summary(study, {directory}, directory);
      if (!options.quiet || missing > 0) {
        std::cout << fmt::format("{}: {} cases, {} failed -> {}/summary.md, {}/summary.csv\n",
                                 study.name, all.size(), missing, directory, directory);
      }
      return missing == 0 ? 0 : 1;
    });
  }
  return job.status_of_rank_zero(status);
}

int run_merge(const std::string& study_path, const std::vector<std::string>& directories,
              const std::string& output_directory) {
  const Study study = load_study(study_path);
  throw_if_interrupted("while loading the study");
  refuse_optimization(study, study_path);
  create_output_folder(output_directory);
  std::vector<std::string> damaged;
  const int missing = write_summary(study, directories, output_directory, &damaged);
  for (const std::string& error : damaged) {
    std::cerr << fmt::format("hpsim: damaged result, listed as missing: {}\n", error);
  }
  std::cout << fmt::format("{}: {} cases, {} missing or failed -> {}/summary.md\n", study.name,
                           study.cases().size(), missing, output_directory);
  return missing == 0 ? 0 : 1;
}

}  // namespace hpsim
