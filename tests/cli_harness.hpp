// The hpsim command line run as a process in a fresh temporary directory: the fixture
// the CLI tests share.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/temporary_folder.hpp"

namespace hpsim::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Single-quotes `word` for /bin/sh.
inline std::string shell_quote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The CLI's working directory is folder_/work; its stdout and stderr go beside it, so
// that work/ holds only what the CLI wrote.
class CliTest : public TemporaryFolderTest {
 protected:
  void SetUp() override {
    TemporaryFolderTest::SetUp();
    std::filesystem::create_directories(work());
  }

  std::filesystem::path work() const { return folder_ / "work"; }

  CommandResult hpsim(const std::vector<std::string>& arguments) const {
    // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on "literal" + string&&.
    std::string command = "cd ";
    command.append(shell_quote(work().string())).append(" && ").append(shell_quote(HPSIM_CLI_PATH));
    for (const std::string& argument : arguments) command.append(" ").append(shell_quote(argument));
    command.append(" >").append(shell_quote((folder_ / "stdout").string()));
    command.append(" 2>").append(shell_quote((folder_ / "stderr").string()));
    const int status = std::system(command.c_str());
    CommandResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_text(folder_ / "stdout");
    result.err = read_text(folder_ / "stderr");
    return result;
  }

  void write(const std::string& name, const std::string& text) const {
    std::ofstream(work() / name) << text;
  }

  // The names of the files in the working directory.
  std::set<std::string> files() const {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(work()))
      names.insert(entry.path().filename());
    return names;
  }
};

}  // namespace hpsim::testing
