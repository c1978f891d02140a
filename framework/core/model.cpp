#include "framework/core/model.hpp"

#include <fmt/format.h>

namespace hpsim {

std::string SourceLocation::to_string() const {
  if (line <= 0) return file;
  return fmt::format("{}:{}:{}", file, line, column);
}

ModelError::ModelError(const SourceLocation& where, const std::string& message)
    : std::runtime_error(where.to_string() + ": " + message), where_(where), message_(message) {}

int Model::find_component(const std::string& name) const {
  if (component_index_.size() != components.size()) {
    component_index_.clear();
    for (std::size_t i = 0; i < components.size(); ++i) {
      component_index_.emplace(components[i].name, static_cast<int>(i));
    }
  }
  const auto found = component_index_.find(name);
  return found == component_index_.end() ? -1 : found->second;
}

std::string Model::port_name(const PortRef& ref) const {
  const ComponentInstance& instance = components.at(ref.component);
  return instance.name + "." + instance.component->declaration().ports.at(ref.port).name;
}

}  // namespace hpsim
