// YAML text parsed for hpsim's loaders: a syntax error becomes a ModelError located at the
// file, line and column of the fault. Internal to the library (it exposes yaml-cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>

namespace hpsim {

struct SourceLocation;

// No netlist, subsystem, parameter, study or state-space file comes near this size (a
// generated 20000-component netlist is 1.6 MiB); the limit keeps a wrong file (a log, a
// data dump) from taking a minute and gigabytes to parse: yaml-cpp needs about 65 times
// the text in memory.
inline constexpr std::uintmax_t kMaxYamlFileBytes = std::uintmax_t{16} << 20;

// YAML nested deeper than about this is refused: yaml-cpp's own limit (0.7), which keeps
// its recursive parser within the stack.
inline constexpr int kMaxYamlNesting = 500;

// `path` names the text in the error; `context` is appended to the message ("" for none).
// SIGINT and SIGTERM stop a long parse with an InterruptedError.
YAML::Node parse_yaml(const std::string& text, const std::string& path,
                      const std::string& context = "");

// The text of the file at `path`, "the <what> file" in messages, which are located at
// `named_at` (the file itself, or the netlist entry that names it). A file that cannot
// be opened, is not a regular file (a directory, a device such as /dev/zero, a FIFO)
// or is larger than kMaxYamlFileBytes is refused with a ModelError. It is read in
// pieces, so that SIGINT and SIGTERM stop a slow read with an InterruptedError.
std::string read_yaml_text(const std::string& path, const std::string& what,
                           const SourceLocation& named_at);

// read_yaml_text then parse_yaml, errors located at the path.
YAML::Node parse_yaml_file(const std::string& path, const std::string& what);

// Throws ModelError at the second of two equal keys in any map of `root` (nested maps and
// lists included), naming the map and where the first one is; yaml-cpp itself keeps both,
// and a lookup sees only the first. A key that is not a plain value is an error too.
// `path` names the text, `what` the document ("study").
void reject_duplicate_keys(const YAML::Node& root, const std::string& path,
                           const std::string& what);

}  // namespace hpsim
