#include "cli/batch.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "framework/study.hpp"
#include "solvers/simulator.hpp"

#ifdef HPSIM_WITH_MPI
#include <mpi.h>
#endif

namespace hpsim::cli {

namespace {

// Ranks of an MPI job: (0, 1) when not started by mpirun.
struct Ranks {
  int rank = 0;
  int size = 1;
};

bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
}

// Cases done, failed and the time left, on one terminal line or as plain lines.
class Progress {
 public:
  Progress(std::size_t total, int rank) : total_(total), rank_(rank), terminal_(::isatty(2) != 0) {}

  void finished(const std::string& name, bool ok, const std::string& error, double seconds) {
    std::lock_guard lock(mutex_);
    ++done_;
    failed_ += ok ? 0 : 1;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_);
    const std::string prefix = rank_ > 0 ? fmt::format("rank {}: ", rank_) : "";
    if (!ok) {
      if (terminal_) std::cerr << "\r\033[K";
      std::cerr << fmt::format("{}case {} failed: {}\n", prefix, name, error);
    }
    if (terminal_) {
      const int width = 30;
      const int filled = static_cast<int>(width * done_ / std::max<std::size_t>(total_, 1));
      std::cerr << fmt::format("\r{}[{}{}] {}/{} done, {} failed, ETA {:.0f} s", prefix,
                               std::string(filled, '#'), std::string(width - filled, '.'), done_,
                               total_, failed_, eta);
      if (done_ == total_) std::cerr << "\n";
    } else if (ok) {
      std::cerr << fmt::format("{}case {}/{} done: {} ({:.2f} s), {} failed, ETA {:.0f} s\n",
                               prefix, done_, total_, name, seconds, failed_, eta);
    }
  }
  std::size_t failed() const { return failed_; }

 private:
  using Clock = std::chrono::steady_clock;
  std::mutex mutex_;
  std::size_t total_, done_ = 0, failed_ = 0;
  int rank_;
  bool terminal_;
  Clock::time_point start_ = Clock::now();
};

}  // namespace

int run_batch(const BatchOptions& options) {
  Ranks ranks;
#ifdef HPSIM_WITH_MPI
  const bool mpi = launched_by_mpi();
  if (mpi) {
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &ranks.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks.size);
  }
#else
  if (launched_by_mpi()) {
    std::cerr << "hpsim: error: this hpsim was built without MPI; use --shard k/N instead\n";
    return 2;
  }
#endif
  Study study = load_study(options.study);
  if (options.max_wall > 0.0) study.max_wall = options.max_wall;
  const std::vector<StudyCase> all = study.cases();
  const std::string directory =
      options.output_directory.empty() ? study.name + "_results" : options.output_directory;
  // This process's share: every size-th case (rank or shard), in study order.
  const int share_count = options.shard_count > 0 ? options.shard_count : ranks.size;
  const int share_index = options.shard_count > 0 ? options.shard_index - 1 : ranks.rank;
  std::vector<const StudyCase*> mine;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % share_count) == share_index) mine.push_back(&all[i]);
  }
  const int jobs =
      options.jobs > 0
          ? options.jobs
          : (ranks.size > 1 ? 1
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  Progress progress(mine.size(), ranks.rank);
  std::atomic<std::size_t> next{0};
  std::atomic<int> resumed{0};
  std::exception_ptr interruption;
  std::mutex interruption_mutex;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < mine.size();) {
      const auto start = std::chrono::steady_clock::now();
      // --resume: a case whose metrics are complete is kept; a failed one runs again.
      if (options.resume) {
        if (const auto previous = read_case(study, *mine[i], directory); previous && previous->ok) {
          ++resumed;
          progress.finished(mine[i]->name, true, "", 0.0);
          continue;
        }
      }
      try {
        const CaseResult result = run_case(study, *mine[i], directory);
        progress.finished(
            mine[i]->name, result.ok, result.error,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      } catch (const InterruptedError&) {
        const std::lock_guard<std::mutex> lock(interruption_mutex);
        if (!interruption) interruption = std::current_exception();
        next = mine.size();  // start no further case
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::min<int>(jobs, static_cast<int>(mine.size())); ++t)
    threads.emplace_back(worker);
  for (std::thread& thread : threads) thread.join();
  // Interrupted: the finished cases stay (`--resume` keeps them), no summary is written.
  if (interruption) std::rethrow_exception(interruption);
  if (resumed > 0) std::cout << fmt::format("{} complete cases kept (--resume)\n", resumed.load());

  long failed = static_cast<long>(progress.failed());
#ifdef HPSIM_WITH_MPI
  if (mpi) {
    long total_failed = 0;
    MPI_Allreduce(&failed, &total_failed, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    failed = total_failed;
  }
#endif
  int status = failed == 0 ? 0 : 1;
  if (options.shard_count > 0) {
    std::cout << fmt::format(
        "shard {}/{}: {} cases in {}, {} failed; combine the shards with "
        "`hpsim merge {} DIR...`\n",
        options.shard_index, options.shard_count, mine.size(), directory, failed, options.study);
  } else if (ranks.rank == 0) {
    const int missing = write_summary(study, {directory}, directory);
    std::cout << fmt::format("{}: {} cases, {} failed -> {}/summary.md, {}/summary.csv\n",
                             study.name, all.size(), missing, directory, directory);
    status = missing == 0 ? 0 : 1;
  }
#ifdef HPSIM_WITH_MPI
  if (mpi) {
    MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Finalize();
  }
#endif
  return status;
}

int run_merge(const std::string& study_path, const std::vector<std::string>& directories,
              const std::string& output_directory) {
  const Study study = load_study(study_path);
  const int missing = write_summary(study, directories, output_directory);
  std::cout << fmt::format("{}: {} cases, {} missing or failed -> {}/summary.md\n", study.name,
                           study.cases().size(), missing, output_directory);
  return missing == 0 ? 0 : 1;
}

}  // namespace hpsim::cli
