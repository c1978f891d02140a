#include "framework/core/plugin.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <mutex>

#include "framework/core/registry.hpp"

namespace hpsim {

namespace {
std::map<std::string, std::vector<std::string>>& loaded_plugins() {
  static std::map<std::string, std::vector<std::string>> plugins;
  return plugins;
}

// One load at a time: the registry holds back one plugin's registrations at a time, and
// a library that is being opened by another thread would look already loaded (dlopen
// runs its registrations only once) but register nothing.
std::mutex& loader_mutex() {
  static std::mutex mutex;
  return mutex;
}
}  // namespace

std::vector<std::string> load_plugin(const std::string& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    throw PluginError(fmt::format("plugin '{}': no such file", path));
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw PluginError(
        fmt::format("plugin '{}' is {}; a plugin must be a shared library file (.so)", path,
                    std::filesystem::is_directory(status) ? "a folder" : "not a regular file"));
  }
  const std::lock_guard lock(loader_mutex());
  const std::string canonical = std::filesystem::canonical(path, error).string();
  if (auto found = loaded_plugins().find(canonical); found != loaded_plugins().end()) {
    return found->second;
  }
  Registry& registry = Registry::instance();
  registry.begin_plugin(path);
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    registry.end_plugin(false);
    throw PluginError(fmt::format("plugin '{}': cannot load: {}", path, dlerror()));
  }
  using AbiFunction = int (*)();
  const auto abi = reinterpret_cast<AbiFunction>(dlsym(handle, "hpsim_plugin_abi_version"));
  if (abi == nullptr) {
    registry.end_plugin(false);
    dlclose(handle);
    throw PluginError(fmt::format(
        "plugin '{}': not an hpsim plugin (no HPSIM_PLUGIN(...) in its sources)", path));
  }
  if (abi() != HPSIM_PLUGIN_ABI_VERSION) {
    const int version = abi();
    registry.end_plugin(false);
    dlclose(handle);
    throw PluginError(fmt::format(
        "plugin '{}': built for component ABI {}, this hpsim has ABI {}: rebuild it against "
        "this hpsim",
        path, version, HPSIM_PLUGIN_ABI_VERSION));
  }
  const std::size_t before = registry.all().size();
  const std::vector<std::string> problems = registry.end_plugin(true);
  if (!problems.empty()) {
    dlclose(handle);
    std::string text;
    for (const std::string& problem : problems) text += "\n  " + problem;
    throw PluginError(fmt::format("plugin '{}': rejected:{}", path, text));
  }
  std::vector<std::string> names;
  for (const ComponentType* type : registry.all()) {
    if (type->origin == path) names.push_back(type->name);
  }
  if (registry.all().size() == before) {
    throw PluginError(fmt::format("plugin '{}': registers no component types", path));
  }
  // The library stays loaded: its code backs the registered types until exit.
  loaded_plugins()[canonical] = names;
  return names;
}

}  // namespace hpsim
