// `hpsim optimize`: the design variables of an optimization study (`kind: optimize`) tuned
// by an NLopt algorithm, each evaluation an ordinary case folder run by the study's case
// runner, the local optimizations (multistarts, enumerated values) in parallel threads and
// MPI ranks. See docs/studies.md.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>

namespace hpsim {

// Where an optimization is, for a progress display (this process's share).
struct OptimizeProgress {
  std::size_t evaluations = 0;  // done: run, kept by --resume, or met before
  std::size_t budget = 0;       // at most: max_evaluations x the local optimizations
  std::size_t runs_done = 0;    // local optimizations finished
  std::size_t runs = 0;
  double best = std::numeric_limits<double>::quiet_NaN();  // best feasible objective so far
  std::string unit;                                        // the objective's
  double elapsed = 0.0;                                    // s
  // s left at most: the wall time per evaluation so far times the budget left; NaN until
  // an evaluation has run.
  double eta = std::numeric_limits<double>::quiet_NaN();
  int rank = 0;
};

struct OptimizeOptions {
  std::string study;
  std::string output_directory;  // default: <study>_results
  int jobs = 0;                  // cases at a time; 0: all cores (1 per MPI rank)
  bool resume = false;           // reuse every case folder whose metrics are complete
  double max_wall = 0.0;         // s per case; 0: the study's setting or none
  bool strict = false;           // a physical-range violation fails its case
  bool quiet = false;            // no line per local optimization, no closing line
  int max_evaluations = 0;       // per local optimization; 0: the study's
  // Called a few times a second, after each evaluation and once at the end; never from two
  // threads at once, nor at once with `on_message`.
  std::function<void(const OptimizeProgress&)> on_progress;
  // Lines about single evaluations and local optimizations. Default: stderr.
  std::function<void(const std::string&)> on_message;
};

// Writes DIR/history.csv (+ history.units.csv), DIR/best.yaml and DIR/summary.md. Returns
// the exit status: 0 when a feasible point was found. Throws ModelError for a study file
// in error, InterruptedError when stopped from outside (the finished cases stay).
int run_optimize(const OptimizeOptions& options);

}  // namespace hpsim
