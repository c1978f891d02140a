#include "framework/netlist/set_file.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "framework/core/model.hpp"
#include "framework/core/yaml_text.hpp"
#include "framework/netlist/loader_detail.hpp"

namespace hpsim {

using netlist_detail::location_of;

std::vector<std::pair<std::string, std::string>> read_set_file(const std::string& path) {
  const YAML::Node root = parse_yaml_file(path, "set file");
  std::vector<std::pair<std::string, std::string>> overrides;
  if (root.IsNull()) return overrides;  // an empty file sets nothing
  if (!root.IsMap()) {
    throw ModelError(location_of(path, root),
                     "a set file must be a map of parameter: value (e.g. 'damper.precharge: "
                     "5 MPa'), as --set takes them");
  }
  reject_duplicate_keys(root, path, "set file");
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!it->first.IsScalar() || it->first.Scalar().empty()) {
      throw ModelError(location_of(path, it->first), "a parameter name must be a plain word");
    }
    if (!it->second.IsScalar()) {
      throw ModelError(location_of(path, it->second),
                       fmt::format("the value of '{}' must be a single value, as --set takes it",
                                   it->first.Scalar()));
    }
    overrides.emplace_back(it->first.Scalar(), it->second.Scalar());
  }
  return overrides;
}

}  // namespace hpsim
