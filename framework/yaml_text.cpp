#include "framework/yaml_text.hpp"

#include "framework/model.hpp"

namespace hpsim {

YAML::Node parse_yaml(const std::string& text, const std::string& path,
                      const std::string& context) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw ModelError(SourceLocation{path, error.mark.line + 1, error.mark.column + 1},
                     "malformed YAML: " + error.msg + context);
  }
}

}  // namespace hpsim
