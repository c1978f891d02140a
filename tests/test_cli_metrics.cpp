// `hpsim run --metrics`: the metrics window, run as a process in a fresh temporary
// directory.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli_harness.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kMassSpringDamper =
    std::string(HPSIM_SOURCE_DIR) + "/models/basics/mass_spring_damper.yaml";

using hpsim::testing::CommandResult;

class CliMetrics : public hpsim::testing::CliTest {
 protected:
  bool wrote_output() const { return fs::exists(work() / "out.csv"); }
};

TEST_F(CliMetrics, AWindowAfterTheEndOfTheRunIsAnError) {
  // Without the check the table showed RMS 0, min inf and max -inf, with exit code 0.
  const CommandResult late = hpsim({"run", kMassSpringDamper, "-o", "out.csv", "--t-end", "2 s",
                                    "--metrics", "--metrics-from", "5 s"});
  EXPECT_NE(late.exit_code, 0) << late.out;
  for (const char* text : {"--metrics-from 5 s", "t_end = 2 s", "no output"}) {
    EXPECT_NE(late.err.find(text), std::string::npos) << "no '" << text << "' in: " << late.err;
  }
  EXPECT_EQ(late.out.find("inf"), std::string::npos) << late.out;
  EXPECT_FALSE(wrote_output()) << "refused before the run";
}

TEST_F(CliMetrics, AWindowEndingAtTheLastOutputHasItsStatistics) {
  // From t_end on the window holds the last row only: min = max, peak-to-peak 0.
  const CommandResult last = hpsim({"run", kMassSpringDamper, "-o", "out.csv", "--t-end", "2 s",
                                    "--metrics", "--metrics-from", "2 s"});
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_NE(last.out.find("metrics over t >= 2 s"), std::string::npos) << last.out;
  EXPECT_EQ(last.out.find("inf"), std::string::npos) << last.out;
  EXPECT_TRUE(wrote_output());
}

}  // namespace
