// Output files written whole or not at all, and never in place of something else.
//
// Every file hpsim writes (run's CSV and units sidecar, a batch's case files and summary,
// state-space files) goes through OutputFile:
// - a regular file, or a name that does not exist yet, is written to a temporary beside it
//   and renamed over it only when every byte is written and closed, so a reader never sees
//   half a file and a failure leaves the old one;
// - a symbolic link is followed: the temporary goes beside its final target, which is
//   replaced, and the link stays;
// - a character device (/dev/null, a terminal) or a FIFO is written directly: renaming a
//   file over it would replace the device; so is a descriptor this process has open
//   (/dev/stdout, /dev/fd/N), whatever it leads to;
// - anything else (a folder, a socket, a block device) is refused before any work.
// Every write, flush and close is checked; on any failure the temporary is removed.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace hpsim {

// A file that cannot be written; what() names the path and the reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputFile {
 public:
  // Throws OutputError when `path` is a kind of file that is refused or cannot be created.
  explicit OutputFile(std::string path);
  ~OutputFile();  // an uncommitted temporary is removed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view text);
  // Writes out and closes the file; afterwards commit() can only fail to rename. Lets a
  // writer of several files finish all of them before it replaces any.
  void finish();
  // finish(), then the temporary replaces the target.
  void commit();

  const std::string& path() const { return path_; }
  // A character device, FIFO or open descriptor, written in place.
  bool is_stream() const { return temporary_.empty(); }

 private:
  void drain();
  [[noreturn]] void fail(const std::string& what, int error_number);

  std::string path_;       // as given, for messages
  std::string target_;     // `path_` with symbolic links resolved
  std::string temporary_;  // empty for a stream
  std::string buffer_;
  int descriptor_ = -1;
  bool committed_ = false;
};

// `text` written to `path` through an OutputFile.
void write_file_atomically(const std::string& path, std::string_view text);

// Creates the folder `path` with its parents. Throws OutputError naming the folder when it
// cannot, or when `path` is something other than a folder (a file of that name).
void create_output_folder(const std::string& path);

// True for the name of a temporary that OutputFile makes ("metrics.csv.tmp-123-4", or
// "metrics.csv.tmp-123" and "metrics.csv.tmp" from earlier hpsims).
bool is_output_temporary(std::string_view file_name);
// Removes the temporaries that a killed process left in `folder` (not in its subfolders);
// returns how many. Throws OutputError when one cannot be removed.
int remove_output_temporaries(const std::string& folder);

}  // namespace hpsim
