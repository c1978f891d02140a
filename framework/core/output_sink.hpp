// Where a run's outputs go: the simulator calls record() at every output time with the
// model's outputs in their declared order. Recorders (framework/io), metrics
// (framework/analysis) and the study runner implement it; the solvers only call it.
#pragma once

#include <span>

namespace hpsim {

class OutputSink {
 public:
  virtual ~OutputSink() = default;
  virtual void record(double t, std::span<const double> values) = 0;
};

}  // namespace hpsim
