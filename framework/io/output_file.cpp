#include "framework/io/output_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <filesystem>
#include <optional>
#include <system_error>
#include <vector>

namespace hpsim {

namespace {

// As many as the kernel follows (ELOOP) before it gives up.
constexpr int kMaxSymbolicLinks = 40;
// Text is handed to the kernel in pieces of this size.
constexpr std::size_t kBufferSize = 1 << 16;

std::string reason(int error_number) { return std::system_category().message(error_number); }

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw OutputError(fmt::format("cannot write '{}': {}", path, why));
}

// The paths that `path` leads to, one per symbolic link followed along its last component;
// the last is no link (or does not exist).
std::vector<std::filesystem::path> link_chain(const std::string& path) {
  std::vector<std::filesystem::path> chain = {path};
  while (chain.size() <= kMaxSymbolicLinks) {
    const std::filesystem::path& current = chain.back();
    struct stat info {};
    if (::lstat(current.c_str(), &info) != 0 || !S_ISLNK(info.st_mode)) return chain;
    std::error_code error;
    const std::filesystem::path link = std::filesystem::read_symlink(current, error);
    if (error) refuse(path, error.message());
    chain.push_back(link.is_absolute() ? link : current.parent_path() / link);
  }
  refuse(path, reason(ELOOP));
}

// The descriptor that a chain of links reaches when it is one this process has open
// already (/dev/stdout, /dev/fd/3, /proc/self/fd/3): the caller's redirection, whose file
// is not ours to replace and whose link may lead to no path at all ("pipe:[123]").
std::optional<int> own_descriptor(const std::vector<std::filesystem::path>& chain) {
  const std::filesystem::path own_folder =
      fmt::format("/proc/{}/fd", static_cast<long>(::getpid()));
  for (const std::filesystem::path& hop : chain) {
    std::error_code error;
    const std::filesystem::path parent = hop.parent_path().empty() ? "." : hop.parent_path();
    if (std::filesystem::canonical(parent, error) != own_folder || error) continue;
    int descriptor = -1;
    const std::string name = hop.filename().string();
    const auto [end, failed] = std::from_chars(name.data(), name.data() + name.size(), descriptor);
    if (failed == std::errc() && end == name.data() + name.size()) return descriptor;
  }
  return std::nullopt;
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISBLK(mode)) return "a block device";
  return "not a regular file";
}

std::string temporary_for(const std::string& target) {
  static std::atomic<unsigned long> serial{0};
  return fmt::format("{}.tmp-{}-{}", target, static_cast<long>(::getpid()), serial++);
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) refuse(path_, "no file name given");
  const std::vector<std::filesystem::path> chain = link_chain(path_);
  if (const std::optional<int> descriptor = own_descriptor(chain)) {
    // Shared with the caller, so that its offset (a file opened with `>`) moves on.
    descriptor_ = ::fcntl(*descriptor, F_DUPFD_CLOEXEC, 0);
    if (descriptor_ < 0) refuse(path_, reason(errno));
    return;
  }
  struct stat info {};
  if (::stat(path_.c_str(), &info) == 0 && (S_ISCHR(info.st_mode) || S_ISFIFO(info.st_mode))) {
    // Opened by the name given, links and all: /dev/stdout leads to "pipe:[123]", which
    // is no path. A FIFO's open waits for its reader, as a shell redirection does.
    descriptor_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (descriptor_ < 0) refuse(path_, reason(errno));
    return;
  }
  target_ = chain.back().string();
  const bool exists = ::stat(target_.c_str(), &info) == 0;
  if (!exists && errno != ENOENT) refuse(path_, reason(errno));
  if (exists && !S_ISREG(info.st_mode)) {
    refuse(path_, fmt::format("it is {}; an output must be a regular file, a character device "
                              "such as /dev/null, or a FIFO",
                              kind_of(info.st_mode)));
  }
  temporary_ = temporary_for(target_);
  descriptor_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (descriptor_ < 0) {
    const int error_number = errno;
    const std::filesystem::path folder = std::filesystem::path(target_).parent_path();
    if (error_number == ENOENT) {
      refuse(path_, fmt::format("the folder '{}' does not exist", folder.string()));
    }
    refuse(path_, reason(error_number));
  }
  // The replacement keeps the permissions of the file it replaces. Best effort: a file
  // system without permissions (vfat) refuses, and the output is no less correct.
  if (exists) (void)::fchmod(descriptor_, info.st_mode & 07777);
}

OutputFile::~OutputFile() {
  if (descriptor_ >= 0) ::close(descriptor_);
  if (!committed_ && !temporary_.empty()) ::unlink(temporary_.c_str());
}

void OutputFile::write(std::string_view text) {
  if (descriptor_ < 0) throw std::logic_error("OutputFile::write after finish or failure");
  buffer_.append(text);
  if (buffer_.size() >= kBufferSize) drain();
}

void OutputFile::drain() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t written = ::write(descriptor_, buffer_.data() + done, buffer_.size() - done);
    if (written < 0 && errno == EINTR) continue;
    // write() returns 0 only for a zero-byte request; treat it as the device being full
    // rather than loop forever.
    if (written <= 0) fail("cannot write", written < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(written);
  }
  buffer_.clear();
}

void OutputFile::finish() {
  if (descriptor_ < 0) return;
  drain();
  // Some file systems (NFS, and any with delayed allocation) report a full disk only here.
  const int closed = ::close(descriptor_);
  descriptor_ = -1;
  if (closed != 0) fail("cannot write", errno);
}

void OutputFile::commit() {
  if (committed_) return;
  finish();
  if (!temporary_.empty() && std::rename(temporary_.c_str(), target_.c_str()) != 0) {
    fail("cannot replace", errno);
  }
  committed_ = true;
}

void OutputFile::fail(const std::string& what, int error_number) {
  if (descriptor_ >= 0) ::close(descriptor_);
  descriptor_ = -1;
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  buffer_.clear();
  committed_ = true;  // nothing left for the destructor to remove
  throw OutputError(fmt::format("{} '{}': {}", what, path_, reason(error_number)));
}

void write_file_atomically(const std::string& path, std::string_view text) {
  OutputFile file(path);
  file.write(text);
  file.commit();
}

void create_output_folder(const std::string& path) {
  // The nearest part of the path that exists has to be a folder: "results/cases" with a
  // file named "results" is that file's error, not "Not a directory".
  std::error_code error;
  for (std::filesystem::path part = path; !part.empty(); part = part.parent_path()) {
    const std::filesystem::file_status status = std::filesystem::status(part, error);
    if (!std::filesystem::exists(status)) {
      if (part == part.parent_path()) break;
      continue;
    }
    if (!std::filesystem::is_directory(status)) {
      throw OutputError(fmt::format(
          "cannot use '{}' as a folder: it is {}", part.string(),
          std::filesystem::is_regular_file(status) ? "a file" : "something else (not a folder)"));
    }
    break;
  }
  std::filesystem::create_directories(path, error);
  if (error) {
    throw OutputError(fmt::format("cannot create the folder '{}': {}", path, error.message()));
  }
}

bool is_output_temporary(std::string_view file_name) {
  // "NAME.tmp-PID-SERIAL" from OutputFile, "NAME.tmp-PID" and "NAME.tmp" from earlier hpsims.
  const std::size_t marker = file_name.rfind(".tmp");
  if (marker == std::string_view::npos || marker == 0) return false;
  std::string_view rest = file_name.substr(marker + 4);
  if (rest.empty()) return true;
  if (rest.front() != '-') return false;
  int fields = 0;
  while (!rest.empty() && rest.front() == '-') {
    rest.remove_prefix(1);
    const std::size_t digits = rest.find_first_not_of("0123456789");
    const std::size_t length = digits == std::string_view::npos ? rest.size() : digits;
    if (length == 0) return false;
    rest.remove_prefix(length);
    ++fields;
  }
  return rest.empty() && fields <= 2;
}

int remove_output_temporaries(const std::string& folder) {
  std::error_code error;
  std::filesystem::directory_iterator entry(folder, error);
  if (error) return 0;  // no folder: nothing left behind
  int removed = 0;
  for (; entry != std::filesystem::directory_iterator(); entry.increment(error)) {
    if (error) break;
    const std::filesystem::path file = entry->path();
    if (!is_output_temporary(file.filename().string()) || !entry->is_regular_file(error)) {
      continue;
    }
    std::filesystem::remove(file, error);
    if (error) {
      throw OutputError(fmt::format("cannot remove the stale temporary file '{}': {}",
                                    file.string(), error.message()));
    }
    ++removed;
  }
  if (error) {
    throw OutputError(fmt::format("cannot list the folder '{}': {}", folder, error.message()));
  }
  return removed;
}

}  // namespace hpsim
