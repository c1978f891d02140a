// Invariants checked on every netlist under models/: it loads, solves a short run, gives
// bit-identical outputs when run twice, conserves fluid mass when its hydraulics are closed
// (no source, tank or pump), and does not gain energy when it is passive and has no input.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "framework/assembly/system.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"

namespace hpsim {
namespace {

namespace fs = std::filesystem;

// Top-level netlists: YAML maps with `components:` and no `subsystem:` key.
std::vector<std::string> model_files() {
  std::vector<std::string> files;
  for (const auto& entry :
       fs::recursive_directory_iterator(fs::path(HPSIM_SOURCE_DIR) / "models")) {
    if (entry.path().extension() != ".yaml") continue;
    const YAML::Node root = YAML::LoadFile(entry.path().string());
    if (root.IsMap() && root["components"] && !root["subsystem"]) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool has_type(const Model& model, const std::set<std::string>& types) {
  return std::any_of(model.components.begin(), model.components.end(),
                     [&](const ComponentInstance& c) { return types.count(c.type->name) > 0; });
}

bool is_hydraulic(const ComponentInstance& c) { return c.type->name.rfind("hydraulic.", 0) == 0; }

// Appends an output for every observable called `name` on components that `keep`.
template <class Keep>
std::vector<int> add_observables(Model& model, const std::string& name, Keep keep) {
  std::vector<int> added;
  for (std::size_t c = 0; c < model.components.size(); ++c) {
    const int index = model.components[c].component->declaration().find_observable(name);
    if (index < 0 || !keep(model.components[c])) continue;
    added.push_back(static_cast<int>(model.outputs.size()));
    model.outputs.push_back(Output{model.components[c].name + "." + name,
                                   "",
                                   static_cast<int>(c),
                                   OutputSource::kObservable,
                                   index,
                                   {}});
  }
  return added;
}

std::vector<double> column_sum(const MemoryRecorder& recorder, const std::vector<int>& columns) {
  std::vector<double> sum(recorder.rows.size(), 0.0);
  for (std::size_t i = 0; i < recorder.rows.size(); ++i) {
    for (int column : columns) sum[i] += recorder.rows[i][static_cast<std::size_t>(column)];
  }
  return sum;
}

const std::set<std::string> kFluidSources = {"hydraulic.pressure_source", "hydraulic.tank",
                                             "hydraulic.flow_source"};
// Anything that feeds the model from outside while it runs.
const std::set<std::string> kInputs = {
    "signal.sine",          "signal.step",       "signal.table",
    "signal.random_binary", "vehicle.road",      "translational.prescribed_motion",
    "translational.force",  "rotational.torque", "hydraulic.pressure_source",
    "hydraulic.flow_source"};

TEST(EveryModel, LoadsSolvesRepeatsExactlyAndKeepsItsInvariants) {
  const std::vector<std::string> files = model_files();
  ASSERT_GE(files.size(), 20u);
  int closed = 0, passive = 0;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    LoadOptions options;
    options.strict = true;  // no variable of any model leaves its physical range
    Model model = load_model(file, options);
    options.t_end =
        model.settings.t_start + std::min(0.3, model.settings.t_end - model.settings.t_start);
    model = load_model(file, options);
    const bool closed_hydraulics =
        std::any_of(model.components.begin(), model.components.end(), is_hydraulic) &&
        !has_type(model, kFluidSources);
    const bool no_input =
        !has_type(model, kInputs) &&
        std::none_of(model.components.begin(), model.components.end(), is_hydraulic);
    const std::vector<int> masses =
        closed_hydraulics ? add_observables(model, "mass", is_hydraulic) : std::vector<int>{};
    const std::vector<int> energies =
        no_input ? add_observables(model, "energy", [](const ComponentInstance&) { return true; })
                 : std::vector<int>{};
    MemoryRecorder first, second, tight;
    try {
      System system(model);
      simulate(system, model.settings, first);
      System again(model);
      simulate(again, model.settings, second);
      if (!masses.empty() || !energies.empty()) {
        // The invariants are checked on a run at tight tolerances, so that what they
        // catch is a leak or a source of energy, not integration error (at rtol 1e-6 an
        // accumulator's gas stiffness turns pressure errors into 1e-4 of the mass).
        SimulationSettings settings = model.settings;
        settings.rtol = std::min(settings.rtol, 1e-10);
        settings.atol = std::min(settings.atol, 1e-12);
        System precise(model);
        simulate(precise, settings, tight);
      }
    } catch (const std::exception& error) {
      ADD_FAILURE() << error.what();
      continue;
    }
    ASSERT_GT(first.rows.size(), 1u);
    // Same netlist, same seed: the same bits.
    EXPECT_EQ(first.times, second.times);
    EXPECT_TRUE(first.rows == second.rows) << "outputs differ between two runs";
    if (!masses.empty()) {
      ++closed;
      const std::vector<double> total = column_sum(tight, masses);
      const auto [low, high] = std::minmax_element(total.begin(), total.end());
      // 1e-7 relative claimed at rtol 1e-10 (measured: a few 1e-9).
      EXPECT_LT((*high - *low) / total.front(), 1e-7) << "fluid mass " << total.front() << " kg";
    }
    if (!energies.empty()) {
      ++passive;
      const std::vector<double> total = column_sum(tight, energies);
      const double scale = std::max(1e-12, std::fabs(total.front()));
      for (std::size_t i = 1; i < total.size(); ++i)
        EXPECT_LE(total[i], total[i - 1] + 1e-9 * scale) << "energy rises at row " << i;
    }
  }
  EXPECT_GE(closed, 10) << "closed hydraulic models checked";
  EXPECT_GE(passive, 1) << "passive models without input checked";
}

}  // namespace
}  // namespace hpsim
