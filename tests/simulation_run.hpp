// A model simulated into memory, with its outputs by name: what most tests look at.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/registry.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"

namespace hpsim::testing {

struct SimulationRun {
  Model model;
  MemoryRecorder recorder;
  SolverStatistics statistics;

  int output(const std::string& name) const {
    for (std::size_t i = 0; i < model.outputs.size(); ++i) {
      if (model.outputs[i].name == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no output " << name;
    return 0;
  }
  std::vector<double> column(const std::string& name) const {
    return recorder.column(static_cast<std::size_t>(output(name)));
  }
};

inline SimulationRun simulate_model(Model model) {
  SimulationRun run{std::move(model), {}, {}};
  System system(run.model);
  run.statistics = simulate(system, run.model.settings, run.recorder);
  return run;
}

// A netlist file of the source tree, e.g. "models/basics/two_volumes.yaml".
inline SimulationRun simulate_file(const std::string& relative_path,
                                   const LoadOptions& options = {}) {
  return simulate_model(load_model(std::string(HPSIM_SOURCE_DIR) + "/" + relative_path, options));
}

// Registers the test-only component `Type` as `name`, with `origin` (a test file) as its
// origin so that the component reference, which lists built-in types, leaves it out.
template <class Type>
void register_test_component(const std::string& name, const std::string& origin) {
  Registry::instance().set_origin(origin);
  Registry::instance().add(
      {name,
       Type::kDescription,
       [](Builder& b) -> std::unique_ptr<Component> { return std::make_unique<Type>(b); },
       {}});
  Registry::instance().set_origin("built-in");
}

// A netlist given as text.
inline SimulationRun simulate_text(const std::string& text, const std::string& name = "test.yaml") {
  return simulate_model(load_model_from_string(text, name));
}

}  // namespace hpsim::testing
