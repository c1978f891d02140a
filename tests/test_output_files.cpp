// Output files: a symbolic link is followed and kept, a character device or FIFO is written
// in place (never replaced by a file), other kinds of file are refused, and a write that
// fails (a full disk) leaves no partial file and no temporary behind. Everything happens in
// a temporary folder; a full disk is a file-size limit (RLIMIT_FSIZE) in a child process.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "framework/io/recorder.hpp"
#include "framework/io/state_space_file.hpp"
#include "framework/numerics/state_space.hpp"
#include "study/study.hpp"
#include "tests/temporary_folder.hpp"

namespace hpsim {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> names_in(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    names.push_back(entry.path().lexically_relative(folder).string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool is_kind(const fs::path& path, mode_t kind) {
  struct stat info {};
  return ::lstat(path.c_str(), &info) == 0 && (info.st_mode & S_IFMT) == kind;
}

const std::vector<Output> kOutputs = {{"x", "m", 0, OutputSource::kObservable, 0, {}},
                                      {"v", "m/s", 0, OutputSource::kObservable, 1, {}}};

// A CSV of `rows` rows through CsvRecorder, committed.
void record_csv(const std::string& path, int rows) {
  CsvRecorder recorder(path, kOutputs);
  for (int i = 0; i < rows; ++i) {
    const double values[] = {0.5 * i, -0.25 * i};
    recorder.record(0.01 * i, values);
  }
  recorder.commit();
}

// `body` in a child process whose files may grow to at most `limit` bytes (past it a write
// fails as on a full disk); true when the child returns true. SIGXFSZ is ignored so that
// the write fails instead of the process dying; SIGALRM ends a child that hangs.
bool in_child_with_file_limit(rlim_t limit, const std::function<bool()>& body) {
  const pid_t child = ::fork();
  if (child == 0) {
    ::alarm(20);
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit size{limit, limit};
    if (::setrlimit(RLIMIT_FSIZE, &size) != 0) ::_exit(3);
    ::_exit(body() ? 0 : 1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

class OutputFiles : public hpsim::testing::TemporaryFolderTest {};

TEST_F(OutputFiles, ASymbolicLinkIsFollowedAndStaysALink) {
  fs::create_directories(folder_ / "data");
  std::ofstream(folder_ / "data" / "real.csv") << "old\n";
  fs::create_symlink("data/real.csv", folder_ / "link.csv");
  record_csv((folder_ / "link.csv").string(), 3);
  EXPECT_TRUE(fs::is_symlink(folder_ / "link.csv"));
  EXPECT_EQ(read_text(folder_ / "data" / "real.csv").rfind("time,x,v\n0,0,-0\n", 0), 0u)
      << read_text(folder_ / "data" / "real.csv");
  EXPECT_EQ(read_text(folder_ / "link.units.csv"), "name,unit\ntime,s\nx,m\nv,m/s\n");
  EXPECT_EQ(names_in(folder_),
            (std::vector<std::string>{"data", "data/real.csv", "link.csv", "link.units.csv"}));
}

TEST_F(OutputFiles, ADanglingSymbolicLinkGetsItsTargetCreated) {
  fs::create_symlink("made.csv", folder_ / "link.csv");
  record_csv((folder_ / "link.csv").string(), 1);
  EXPECT_TRUE(fs::is_symlink(folder_ / "link.csv"));
  EXPECT_TRUE(is_kind(folder_ / "made.csv", S_IFREG));
}

TEST_F(OutputFiles, AReplacedFileKeepsItsPermissions) {
  const fs::path path = folder_ / "out.csv";
  std::ofstream(path) << "old\n";
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  record_csv(path.string(), 1);
  EXPECT_EQ(fs::status(path).permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST_F(OutputFiles, AFifoIsWrittenInPlaceForItsReader) {
  const fs::path fifo = folder_ / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const fs::path received = folder_ / "received";
  // The reader: another process, as `hpsim run -o pipe.csv | ...` would have.
  const pid_t reader = ::fork();
  if (reader == 0) {
    ::alarm(20);
    std::ifstream in(fifo, std::ios::binary);
    std::ofstream(received, std::ios::binary) << in.rdbuf();
    ::_exit(0);
  }
  record_csv(fifo.string(), 2);
  int status = 0;
  ::waitpid(reader, &status, 0);
  EXPECT_TRUE(WIFEXITED(status)) << "the reader was never given the rows";
  EXPECT_TRUE(is_kind(fifo, S_IFIFO)) << "the FIFO was replaced";
  EXPECT_EQ(read_text(received), "time,x,v\n0,0,-0\n0.01,0.5,-0.25\n");
  // No units sidecar beside a stream, and no temporary.
  EXPECT_EQ(names_in(folder_), (std::vector<std::string>{"pipe.csv", "received"}));
}

// `-o /dev/stdout > file`: the caller's descriptor is written through, not replaced, and
// no units file is made beside it (in /dev). /proc/self/fd is the same without /dev.
TEST_F(OutputFiles, ADescriptorOfThisProcessIsWrittenThrough) {
  const fs::path file = folder_ / "redirected.csv";
  const int descriptor = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(descriptor, 0);
  EXPECT_NO_THROW(record_csv("/proc/self/fd/" + std::to_string(descriptor), 1));
  ::close(descriptor);
  EXPECT_EQ(read_text(file), "time,x,v\n0,0,-0\n");
  EXPECT_EQ(names_in(folder_), std::vector<std::string>{"redirected.csv"});
}

TEST_F(OutputFiles, ACharacterDeviceIsWrittenInPlace) {
  const fs::path device = folder_ / "null";
  if (::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    GTEST_SKIP() << "cannot make a device node here: " << std::strerror(errno);
  }
  record_csv(device.string(), 2);
  StateSpaceModel model;
  model.A = Eigen::MatrixXd::Identity(1, 1);
  model.B = model.C = model.D = Eigen::MatrixXd::Ones(1, 1);
  write_state_space(model, device.string());
  EXPECT_TRUE(is_kind(device, S_IFCHR)) << "the device was replaced by a file";
  EXPECT_EQ(names_in(folder_), std::vector<std::string>{"null"});
}

TEST_F(OutputFiles, AFullDeviceIsAnErrorNamingIt) {
  const fs::path device = folder_ / "full";
  if (::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) {
    GTEST_SKIP() << "cannot make a device node here: " << std::strerror(errno);
  }
  try {
    record_csv(device.string(), 2);
    ADD_FAILURE() << "writing to a full device succeeded";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find("'" + device.string() + "'"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("No space left on device"), std::string::npos)
        << error.what();
  }
  EXPECT_TRUE(is_kind(device, S_IFCHR));
  EXPECT_EQ(names_in(folder_), std::vector<std::string>{"full"});
}

// What a failed CsvRecorder says, or "" when it did not fail.
std::string recorder_error(const fs::path& path) {
  try {
    CsvRecorder recorder(path.string(), kOutputs);
  } catch (const std::exception& error) {
    return error.what();
  }
  return {};
}

TEST_F(OutputFiles, AFolderIsRefusedBeforeAnythingIsWritten) {
  fs::create_directories(folder_ / "results.csv");
  const std::string message = recorder_error(folder_ / "results.csv");
  EXPECT_NE(message.find("it is a folder"), std::string::npos) << message;
  EXPECT_EQ(names_in(folder_), std::vector<std::string>{"results.csv"});
}

TEST_F(OutputFiles, ASocketIsRefusedAndKept) {
  const fs::path path = folder_ / "socket.csv";
  const int socket = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  ASSERT_LT(path.string().size(), sizeof(address.sun_path));
  std::strcpy(address.sun_path, path.c_str());
  ASSERT_EQ(::bind(socket, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
  const std::string message = recorder_error(path);
  ::close(socket);
  EXPECT_NE(message.find("it is a socket"), std::string::npos) << message;
  EXPECT_TRUE(is_kind(path, S_IFSOCK));
}

TEST_F(OutputFiles, AMissingFolderIsNamed) {
  const std::string message = recorder_error(folder_ / "nowhere" / "out.csv");
  EXPECT_NE(message.find("the folder '" + (folder_ / "nowhere").string() + "' does not exist"),
            std::string::npos)
      << message;
}

// A full disk at the first byte, within the first buffer, and past it.
const rlim_t kFileLimits[] = {0, 100, 70000};

TEST_F(OutputFiles, OnAFullDiskARecorderLeavesNothingBehind) {
  const fs::path path = folder_ / "out.csv";
  for (const rlim_t limit : kFileLimits) {
    EXPECT_TRUE(in_child_with_file_limit(
        limit,
        [&] {
          try {
            record_csv(path.string(), 5000);  // about 100 kB
            return false;
          } catch (const std::exception& error) {
            return std::string(error.what()).find("File too large") != std::string::npos;
          }
        }))
        << "limit " << limit;
    EXPECT_TRUE(fs::is_empty(folder_))
        << "limit " << limit << ": " << ::testing::PrintToString(names_in(folder_));
  }
}

TEST_F(OutputFiles, OnAFullDiskASummaryIsNotReplaced) {
  Study study;
  study.name = "full";
  study.file = (folder_ / "full.yaml").string();
  study.variants = {{"a", "a.yaml", {}}, {"b", "b.yaml", {}}};
  study.metrics = {{"m", "x", "rms", 0.0, 0.34, true}};
  std::ofstream(folder_ / "summary.csv") << "before\n";
  for (const rlim_t limit : {rlim_t{0}, rlim_t{100}}) {
    EXPECT_TRUE(in_child_with_file_limit(
        limit,
        [&] {
          try {
            write_summary(study, {folder_.string()}, folder_.string());
            return false;
          } catch (const std::exception& error) {
            return std::string(error.what()).find("File too large") != std::string::npos;
          }
        }))
        << "limit " << limit;
    EXPECT_EQ(names_in(folder_), std::vector<std::string>{"summary.csv"}) << "limit " << limit;
    EXPECT_EQ(read_text(folder_ / "summary.csv"), "before\n");
  }
}

TEST_F(OutputFiles, OnAFullDiskAFailedCaseLeavesNoPartialFile) {
  Study study;
  study.name = "full";
  study.file = std::string(HPSIM_SOURCE_DIR) + "/models/studies/full.yaml";
  study.variants = {{"a", "../basics/mass_spring_damper.yaml", {}}};
  study.metrics = {{"x_rms", "x", "rms", 0.0, 0.34, true}};
  study.t_end = 0.5;
  const std::vector<StudyCase> cases = study.cases();
  ASSERT_EQ(cases.size(), 1u);
  for (const rlim_t limit : {rlim_t{0}, rlim_t{100}}) {
    EXPECT_TRUE(in_child_with_file_limit(
        limit,
        [&] {
          const CaseResult result = run_case(study, cases[0], folder_.string());
          return !result.ok && result.error.find("File too large") != std::string::npos;
        }))
        << "limit " << limit;
    // Only an error.txt may be there, and then whole; nothing else that is a file.
    for (const std::string& name : names_in(folder_)) {
      if (fs::is_directory(folder_ / name)) continue;
      EXPECT_EQ(fs::path(name).filename(), "error.txt") << "limit " << limit << ": " << name;
      const std::string text = read_text(folder_ / name);
      EXPECT_TRUE(text.find("File too large\n") != std::string::npos) << text;
    }
    fs::remove_all(folder_ / "cases");
  }
}

}  // namespace
}  // namespace hpsim
