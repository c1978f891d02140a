#include "framework/core/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <mutex>
#include <regex>
#include <stdexcept>

namespace hpsim {

Registry& Registry::instance() {
  static Registry registry;
  return registry;
}

bool valid_type_name(std::string_view name) {
  static const std::regex pattern("[a-z][a-z0-9_]*\\.[a-z][a-z0-9_]*");
  return std::regex_match(name.begin(), name.end(), pattern);
}

void Registry::add(ComponentType type) {
  std::string problem;
  {
    const std::unique_lock lock(mutex_);
    if (loading_plugin_) {
      type.origin = origin_;
      pending_.push_back(std::move(type));
      return;
    }
    if (!valid_type_name(type.name)) {
      problem =
          fmt::format("component type name '{}' is not of the form domain.snake_case", type.name);
    } else if (const ComponentType* existing = find_locked(type.name)) {
      problem = fmt::format("component type '{}' registered twice ({} and {})", type.name,
                            existing->origin, origin_);
    } else {
      type.origin = origin_;
      types_.push_back(std::make_unique<ComponentType>(std::move(type)));
    }
  }
  // Thrown without the lock: unwinding takes the dynamic loader's lock, which a thread
  // in dlopen() holds while its plugin's registrations wait for this one.
  if (!problem.empty()) throw std::invalid_argument(problem);
}

void Registry::set_origin(std::string origin) {
  const std::unique_lock lock(mutex_);
  origin_ = std::move(origin);
}

void Registry::begin_plugin(std::string origin) {
  const std::unique_lock lock(mutex_);
  origin_ = std::move(origin);
  loading_plugin_ = true;
  pending_.clear();
}

std::vector<std::string> Registry::end_plugin(bool accept) {
  const std::unique_lock lock(mutex_);
  loading_plugin_ = false;
  std::vector<ComponentType> pending = std::move(pending_);
  pending_.clear();
  std::vector<std::string> problems;
  if (accept) {
    for (std::size_t i = 0; i < pending.size(); ++i) {
      const ComponentType& type = pending[i];
      if (!valid_type_name(type.name)) {
        problems.push_back(
            fmt::format("type name '{}' is not of the form domain.snake_case", type.name));
      } else if (const ComponentType* existing = find_locked(type.name)) {
        problems.push_back(
            fmt::format("type '{}' is already registered by {}", type.name, existing->origin));
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (pending[j].name == type.name) {
          problems.push_back(fmt::format("type '{}' is registered twice", type.name));
        }
      }
    }
    if (problems.empty()) {
      for (ComponentType& type : pending)
        types_.push_back(std::make_unique<ComponentType>(std::move(type)));
    }
  }
  origin_ = "built-in";
  return problems;
}

const ComponentType* Registry::find(std::string_view name) const {
  const std::shared_lock lock(mutex_);
  return find_locked(name);
}

const ComponentType* Registry::find_locked(std::string_view name) const {
  for (const auto& type : types_) {
    if (type->name == name) return type.get();
  }
  return nullptr;
}

std::vector<const ComponentType*> Registry::all() const {
  std::vector<const ComponentType*> sorted;
  {
    const std::shared_lock lock(mutex_);
    for (const auto& type : types_) sorted.push_back(type.get());
  }
  std::sort(sorted.begin(), sorted.end(),
            [](const ComponentType* a, const ComponentType* b) { return a->name < b->name; });
  return sorted;
}

}  // namespace hpsim
