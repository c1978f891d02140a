// `hpsim batch`: the cases of a study run in parallel (threads, MPI ranks or shards).
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace hpsim {

// Where a batch is, for a progress display: counts of this process's share of the cases
// (a rank's or a shard's; all of them in a single process).
struct BatchProgress {
  std::size_t done = 0;    // finished: run, failed, or kept by --resume
  std::size_t failed = 0;  // of those
  std::size_t total = 0;
  double elapsed = 0.0;  // s since the cases started
  // s left: the wall time per case run so far (kept ones cost nothing) times the cases
  // left; NaN until a case has run.
  double eta = std::numeric_limits<double>::quiet_NaN();
  int rank = 0;  // the MPI rank (0 without MPI)
};

struct BatchOptions {
  std::string study;
  std::string output_directory;
  int jobs = 0;         // 0: all cores
  int shard_index = 0;  // 1-based; 0: no sharding
  int shard_count = 0;
  bool resume = false;    // keep cases whose metrics are complete
  double max_wall = 0.0;  // s per case; 0: the study's setting or none
  bool strict = false;    // a physical-range violation fails its case
  // A set file (best.yaml of `hpsim optimize`): its overrides come first in every case, so
  // that the study's own (variants, sweep, repeats) win over them.
  std::string set_file;
  // No line per finished case and no closing line on stdout; failures and warnings are
  // still reported.
  bool quiet = false;
  // Called a few times a second while the cases run, after each case, and once when they
  // are all done; never from two threads at once, nor at once with `on_message`.
  std::function<void(const BatchProgress&)> on_progress;
  // Each line the batch says about a case: a failure, a warning, a damaged result kept
  // from an earlier run, and (when stderr is not a terminal and not `quiet`) each case
  // done. Default: written to stderr.
  std::function<void(const std::string&)> on_message;
};

// Returns the exit status: 0 when every case of this process's share succeeded.
int run_batch(const BatchOptions& options);

// `hpsim merge`: the summary of a study from the case folders under `directories`.
int run_merge(const std::string& study, const std::vector<std::string>& directories,
              const std::string& output_directory);

}  // namespace hpsim
