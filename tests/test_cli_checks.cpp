// What `hpsim run`, `check` and `batch` say about a run that leaves its physical range, a
// port left open and a component that throws, run as processes.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "tests/cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using hpsim::testing::CommandResult;
using hpsim::testing::read_text;

const std::string kDrainedVolume =
    read_text(std::string(HPSIM_SOURCE_DIR) + "/tests/data/drained_volume.yaml");

int count(const std::string& text, const std::string& part) {
  int found = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++found;
  return found;
}

// Every file under `folder`, as paths relative to it.
std::set<std::string> tree(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    names.insert(fs::relative(entry.path(), folder).string());
  return names;
}

class CliChecks : public hpsim::testing::CliTest {};

TEST_F(CliChecks, ARunLeavingItsRangeWarnsOnceAndSummarizesWithExitZero) {
  write("drain.yaml", kDrainedVolume);
  const CommandResult result = hpsim({"run", "drain.yaml", "-o", "out.csv", "-q"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(count(result.err, "left its physical range >= 2000 Pa"), 1) << result.err;
  EXPECT_EQ(count(result.err, "hpsim: warning: 1 variable left its physical range"), 1)
      << result.err;
  EXPECT_NE(result.err.find("farthest at t = 2 s"), std::string::npos) << result.err;
  EXPECT_EQ(files(), (std::set<std::string>{"drain.yaml", "out.csv", "out.units.csv"}));
}

TEST_F(CliChecks, StrictStopsTheRunWithNoOutputLeft) {
  write("drain.yaml", kDrainedVolume);
  const CommandResult result = hpsim({"run", "drain.yaml", "-o", "out.csv", "--strict"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("hpsim: error: simulation stopped at t = 0.0083"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("drain.yaml:5:3: component 'tank' (hydraulic.volume)"),
            std::string::npos)
      << result.err;
  EXPECT_EQ(files(), (std::set<std::string>{"drain.yaml"}));
}

TEST_F(CliChecks, CheckAndRunWarnAboutPortsConnectedToNothingButOptionalOnes) {
  // The tyre's steer input is optional: no warning for it; its x, y and spin ports are not.
  write("open.yaml", R"(
components:
  road: {type: vehicle.road, kind: sine, amplitude: 0 m}
  tyre: {type: vehicle.tyre, stiffness: 400 kN/m, radius: 0.5 m,
         longitudinal_stiffness: 190 kN, cornering_stiffness: 199 kN/rad}
  wheel: {type: translational.mass, mass: 500 kg}
connections:
  - [road.y, tyre.road]
  - [tyre.hub, wheel.p]
simulation: {t_end: 0.1 s}
)");
  for (const std::vector<std::string>& command :
       {std::vector<std::string>{"check", "open.yaml"}, {"run", "open.yaml", "-o", "out.csv"}}) {
    const CommandResult result = hpsim(command);
    for (const char* port : {"'x'", "'y'", "'spin'"}) {
      EXPECT_NE(result.err.find(std::string("open.yaml:4:3: component 'tyre' (vehicle.tyre): "
                                            "port ") +
                                port + " is connected to nothing"),
                std::string::npos)
          << command[0] << ": " << result.err;
    }
    EXPECT_EQ(result.err.find("'steer'"), std::string::npos) << command[0] << ": " << result.err;
  }
}

TEST_F(CliChecks, ABatchRecordsWarningsPerCaseAndStrictFailsThoseCases) {
  write("drain.yaml", kDrainedVolume);
  std::string filled = kDrainedVolume;
  filled.replace(filled.find("flow: -1 L/min"), 14, "flow: 1 L/min");
  write("well.yaml", filled);

  write("study.yaml", R"(
study: drains
variants:
  - {name: filled, model: well.yaml}
  - {name: drained, model: drain.yaml}
metrics:
  - {output: p, statistic: min}
)");
  const CommandResult warned = hpsim({"batch", "study.yaml", "-o", "warned", "-j", "2"});
  EXPECT_EQ(warned.exit_code, 0) << warned.err;
  EXPECT_NE(warned.err.find("case drained: warning: 1 variable left its physical range"),
            std::string::npos)
      << warned.err;
  const std::string summary = read_text(work() / "warned" / "summary.md");
  EXPECT_NE(summary.find("## Physical-range warnings"), std::string::npos) << summary;
  EXPECT_NE(summary.find("- drained: component 'tank' (hydraulic.volume) pressure at port a"),
            std::string::npos)
      << summary;
  EXPECT_EQ(summary.find("- filled:"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(work() / "warned" / "cases" / "drained" / "warnings.txt"));
  EXPECT_FALSE(fs::exists(work() / "warned" / "cases" / "filled" / "warnings.txt"));

  const CommandResult strict =
      hpsim({"batch", "study.yaml", "-o", "strict", "-j", "2", "--strict"});
  EXPECT_EQ(strict.exit_code, 1) << strict.err;
  EXPECT_NE(read_text(work() / "strict" / "cases" / "drained" / "error.txt")
                .find("simulation stopped at t = 0.0083"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(work() / "strict" / "cases" / "filled" / "metrics.csv"));
}

TEST_F(CliChecks, AComponentThrowingAnIntFailsOnlyItsCaseAndLeavesNoTemporaries) {
  write("throws.yaml", std::string(R"(
plugins: [)") + HPSIM_THROWING_PLUGIN +
                           R"(]
components:
  supply: {type: hydraulic.pressure_source, pressure: 10 bar}
  orifice: {type: hydraulic.turbulent_orifice, diameter: 1 mm}
  volume: {type: plugintest.throwing, throw: int, at: 0.25 s}
connections:
  - [supply.a, orifice.a]
  - [orifice.b, volume.a]
outputs: {p: volume.a}
simulation: {t_end: 1 s}
)");
  write("study.yaml", R"(
study: throws
variants:
  - {name: early, model: throws.yaml, set: {volume.at: 0.25 s}}
  - {name: never, model: throws.yaml, set: {volume.at: 10 s}}
metrics:
  - {output: p, statistic: max}
)");
  const CommandResult run = hpsim({"run", "throws.yaml", "-o", "r.csv"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("component 'volume' (plugintest.throwing) failed in its residual"),
            std::string::npos)
      << run.err;
  const CommandResult batch = hpsim({"batch", "study.yaml", "-o", "out", "-j", "2"});
  EXPECT_EQ(batch.exit_code, 1) << batch.err;
  EXPECT_NE(batch.err.find("case early failed"), std::string::npos) << batch.err;
  EXPECT_TRUE(fs::exists(work() / "out" / "cases" / "never" / "metrics.csv"));
  EXPECT_EQ(tree(work() / "out"),
            (std::set<std::string>{"cases", "cases/early", "cases/early/error.txt", "cases/never",
                                   "cases/never/metrics.csv", "cases/never/result.csv",
                                   "cases/never/result.units.csv", "summary.csv", "summary.md"}));
  EXPECT_EQ(files(), (std::set<std::string>{"out", "study.yaml", "throws.yaml"}));
}

}  // namespace
