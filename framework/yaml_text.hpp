// YAML text parsed for hpsim's loaders: a syntax error becomes a ModelError located at the
// file, line and column of the fault. Internal to the library (it exposes yaml-cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace hpsim {

// `path` names the text in the error; `context` is appended to the message ("" for none).
YAML::Node parse_yaml(const std::string& text, const std::string& path,
                      const std::string& context = "");

}  // namespace hpsim
