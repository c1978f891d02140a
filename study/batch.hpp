// `hpsim batch`: the cases of a study run in parallel (threads, MPI ranks or shards).
#pragma once

#include <string>
#include <vector>

namespace hpsim {

struct BatchOptions {
  std::string study;
  std::string output_directory;
  int jobs = 0;         // 0: all cores
  int shard_index = 0;  // 1-based; 0: no sharding
  int shard_count = 0;
  bool resume = false;    // keep cases whose metrics are complete
  double max_wall = 0.0;  // s per case; 0: the study's setting or none
  bool strict = false;    // a physical-range violation fails its case
};

// Returns the exit status: 0 when every case of this process's share succeeded.
int run_batch(const BatchOptions& options);

// `hpsim merge`: the summary of a study from the case folders under `directories`.
int run_merge(const std::string& study, const std::vector<std::string>& directories,
              const std::string& output_directory);

}  // namespace hpsim
