// YAML text parsed for hpsim's loaders: a syntax error becomes a ModelError located at the
// file, line and column of the fault. Internal to the library (it exposes yaml-cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace hpsim {

// `path` names the text in the error; `context` is appended to the message ("" for none).
YAML::Node parse_yaml(const std::string& text, const std::string& path,
                      const std::string& context = "");

// The same from the file at `path`; a file that cannot be read is "cannot open the <what>
// file" located at the path.
YAML::Node parse_yaml_file(const std::string& path, const std::string& what);

// Throws ModelError at the second of two equal keys in any map of `root` (nested maps and
// lists included), naming the map and where the first one is; yaml-cpp itself keeps both,
// and a lookup sees only the first. A key that is not a plain value is an error too.
// `path` names the text, `what` the document ("study").
void reject_duplicate_keys(const YAML::Node& root, const std::string& path,
                           const std::string& what);

}  // namespace hpsim
