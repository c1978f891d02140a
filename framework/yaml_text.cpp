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

YAML::Node parse_yaml_file(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ModelError(SourceLocation{path, 0, 0}, "cannot open the " + what + " file");
  } catch (const YAML::Exception& error) {
    throw ModelError(SourceLocation{path, error.mark.line + 1, error.mark.column + 1},
                     "malformed YAML: " + error.msg);
  }
}

}  // namespace hpsim
