// Component plugins: shared libraries of components loaded at run time.
//
// A plugin is compiled against the installed hpsim (find_package(hpsim)), registers its
// components with HPSIM_REGISTER_COMPONENT exactly as built-in ones do, and contains
// HPSIM_PLUGIN("name") once. `hpsim run --plugin lib.so` or a netlist's `plugins:` list
// loads it.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

// Bumped whenever the component API changes incompatibly.
#define HPSIM_PLUGIN_ABI_VERSION 3

#define HPSIM_PLUGIN(plugin_name)                                                     \
  extern "C" __attribute__((visibility("default"))) int hpsim_plugin_abi_version() {  \
    return HPSIM_PLUGIN_ABI_VERSION;                                                  \
  }                                                                                   \
  extern "C" __attribute__((visibility("default"))) const char* hpsim_plugin_name() { \
    return plugin_name;                                                               \
  }

namespace hpsim {

class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads the plugin at `path` once (later calls with the same file do nothing) and
// returns its component type names. Throws PluginError naming the file when it is
// missing, not a plugin, built for another ABI, or registers a type that exists.
std::vector<std::string> load_plugin(const std::string& path);

}  // namespace hpsim
