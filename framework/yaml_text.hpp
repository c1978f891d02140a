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

}  // namespace hpsim
