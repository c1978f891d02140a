// Component types by name ("hydraulic.orifice"), and their construction.
#pragma once

#include <functional>
#include <memory>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <vector>

#include "framework/core/component.hpp"

namespace hpsim {

struct ComponentType {
  std::string name;         // domain.snake_case
  std::string description;  // the equations and notes shown by `describe`
  std::function<std::unique_ptr<Component>(Builder&)> create;
  std::string origin;  // "built-in" or the plugin file that registered it
};

// Safe to use from several threads: batch workers look types up while another loads a
// plugin. Types are never removed, so a pointer from find() or all() stays valid.
class Registry {
 public:
  static Registry& instance();

  // Adds a type; throws std::invalid_argument for a malformed or duplicate name.
  void add(ComponentType type);
  const ComponentType* find(std::string_view name) const;
  // All types sorted by name.
  std::vector<const ComponentType*> all() const;
  // The origin recorded for types added from now on.
  void set_origin(std::string origin);

  // While a plugin loads, its registrations are held back (a static initializer must
  // not throw) until end_plugin() accepts them all or none. Returns the problems found:
  // malformed or duplicate names. One plugin at a time: load_plugin() serializes them.
  void begin_plugin(std::string origin);
  std::vector<std::string> end_plugin(bool accept);

 private:
  const ComponentType* find_locked(std::string_view name) const;

  mutable std::shared_mutex mutex_;
  std::vector<std::unique_ptr<ComponentType>> types_;
  std::vector<ComponentType> pending_;
  bool loading_plugin_ = false;
  std::string origin_ = "built-in";
};

// True for names of the form domain.snake_case.
bool valid_type_name(std::string_view name);

// Constructs a component of `type` reading parameters from `reader`.
std::unique_ptr<Component> construct_component(const ComponentType& type, ParameterReader& reader);

}  // namespace hpsim

// Registers `Class` (constructible from Builder&) under `type_name`, with the
// description text `Class::kDescription`. Use once per type, at namespace scope.
#define HPSIM_REGISTER_COMPONENT(Class, type_name) \
  HPSIM_REGISTER_COMPONENT_AS(Class, type_name, __COUNTER__)
#define HPSIM_REGISTER_COMPONENT_AS(Class, type_name, counter) \
  HPSIM_REGISTER_COMPONENT_IMPL(Class, type_name, counter)
#define HPSIM_REGISTER_COMPONENT_IMPL(Class, type_name, counter)                     \
  namespace {                                                                        \
  [[maybe_unused]] const bool hpsim_registered_##counter = [] {                      \
    ::hpsim::Registry::instance().add({type_name,                                    \
                                       std::string(Class::kDescription),             \
                                       [](::hpsim::Builder& builder) {               \
                                         return std::unique_ptr<::hpsim::Component>( \
                                             std::make_unique<Class>(builder));      \
                                       },                                            \
                                       {}});                                         \
    return true;                                                                     \
  }();                                                                               \
  }
