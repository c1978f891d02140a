// Plugins: a good one loads and its component works in a netlist; every way of being
// a bad plugin is a clear error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "framework/assembly/system.hpp"
#include "framework/core/plugin.hpp"
#include "framework/core/registry.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"

namespace hpsim {
namespace {

std::string plugin_error(const std::string& path) {
  try {
    load_plugin(path);
  } catch (const PluginError& error) {
    return error.what();
  }
  ADD_FAILURE() << path << " loaded";
  return {};
}

TEST(Plugins, AGoodPluginRegistersItsTypesOnce) {
  const std::vector<std::string> types = load_plugin(HPSIM_GAIN_PLUGIN);
  EXPECT_EQ(types, std::vector<std::string>{"plugintest.gain"});
  const ComponentType* gain = Registry::instance().find("plugintest.gain");
  ASSERT_NE(gain, nullptr);
  EXPECT_EQ(gain->origin, HPSIM_GAIN_PLUGIN);
  EXPECT_EQ(load_plugin(HPSIM_GAIN_PLUGIN), types);  // loading again is harmless
}

TEST(Plugins, NetlistLoadsItsPluginsRelativeToItself) {
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("hpsim_plugin_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory / "lib");
  // A link, not a copy: a second copy of the library would register its type twice.
  std::filesystem::remove(directory / "lib" / "gain.so");
  std::filesystem::create_symlink(HPSIM_GAIN_PLUGIN, directory / "lib" / "gain.so");
  const std::string netlist = (directory / "gain.yaml").string();
  std::ofstream(netlist) << R"(
plugins: [lib/gain.so]
components:
  wave: {type: signal.sine, amplitude: 1, frequency: 1 Hz}
  double: {type: plugintest.gain, gain: 2}
connections:
  - [wave.y, double.u]
outputs: {wave: wave.y, doubled: double.y}
simulation: {t_end: 1 s, output_interval: 0.1 s}
)";
  const Model model = load_model(netlist);
  System system(model);
  MemoryRecorder recorder;
  simulate(system, model.settings, recorder);
  for (const auto& row : recorder.rows) EXPECT_NEAR(row[1], 2.0 * row[0], 1e-6);
  std::filesystem::remove_all(directory);
}

TEST(Plugins, MissingFileIsNamed) {
  EXPECT_NE(
      plugin_error("/nonexistent/libnothing.so").find("'/nonexistent/libnothing.so': no such file"),
      std::string::npos);
}

TEST(Plugins, ALibraryWithoutTheMarkerIsNotAPlugin) {
  EXPECT_NE(plugin_error(HPSIM_UNMARKED_PLUGIN).find("not an hpsim plugin"), std::string::npos);
}

TEST(Plugins, AnotherAbiIsRejectedWithBothVersions) {
  const std::string message = plugin_error(HPSIM_WRONG_ABI_PLUGIN);
  EXPECT_NE(message.find("ABI 999"), std::string::npos) << message;
  EXPECT_NE(message.find("ABI " + std::to_string(HPSIM_PLUGIN_ABI_VERSION)), std::string::npos)
      << message;
}

TEST(Plugins, ADuplicateTypeNameIsRejectedAndTheBuiltInKept) {
  const std::string message = plugin_error(HPSIM_DUPLICATE_PLUGIN);
  EXPECT_NE(message.find("'hydraulic.orifice' is already registered by built-in"),
            std::string::npos)
      << message;
  EXPECT_EQ(Registry::instance().find("hydraulic.orifice")->origin, "built-in");
}

TEST(Plugins, ANetlistNamesThePluginEntryThatFailed) {
  try {
    load_model_from_string("plugins: [missing.so]\ncomponents: {}\n", "/tmp/plugins.yaml");
    ADD_FAILURE() << "loaded";
  } catch (const ModelError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("/tmp/plugins.yaml:1:11: plugin '/tmp/missing.so': no such file"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace hpsim
