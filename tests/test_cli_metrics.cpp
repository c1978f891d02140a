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

namespace {

namespace fs = std::filesystem;

const std::string kMassSpringDamper =
    std::string(HPSIM_SOURCE_DIR) + "/models/basics/mass_spring_damper.yaml";

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string shell_quote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

class CliMetrics : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    root_ = fs::temp_directory_path() /
            ("hpsim-cli-metrics-" + test + "-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "work");
  }
  void TearDown() override { fs::remove_all(root_); }

  CommandResult hpsim(const std::vector<std::string>& arguments) const {
    std::string command = "cd ";
    command.append(shell_quote((root_ / "work").string()))
        .append(" && ")
        .append(shell_quote(HPSIM_CLI_PATH));
    for (const std::string& argument : arguments) command.append(" ").append(shell_quote(argument));
    command.append(" >").append(shell_quote((root_ / "stdout").string()));
    command.append(" 2>").append(shell_quote((root_ / "stderr").string()));
    const int status = std::system(command.c_str());
    CommandResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_text(root_ / "stdout");
    result.err = read_text(root_ / "stderr");
    return result;
  }

  bool wrote_output() const { return fs::exists(root_ / "work" / "out.csv"); }

 private:
  fs::path root_;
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
