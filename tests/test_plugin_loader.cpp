// The plugin loader used from several threads at once (batch workers loading models that
// name plugins), and what it says about a path that is not a library file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "framework/core/plugin.hpp"
#include "framework/core/registry.hpp"
#include "study/study.hpp"

namespace hpsim {
namespace {

namespace fs = std::filesystem;

// ctest runs each test in its own process, so the plugin is not loaded yet here and the
// threads race for its first load. (Within one hpsim_tests run another test may have
// loaded it first; then this checks only that loading again is harmless.)
TEST(PluginLoader, ThreadsLoadingOnePluginAtOnceAllGetItsTypes) {
  constexpr int kThreads = 8;
  std::atomic<int> waiting{kThreads};
  std::vector<std::vector<std::string>> types(kThreads);
  std::vector<std::string> errors(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      --waiting;
      while (waiting > 0) std::this_thread::yield();  // all start together
      try {
        types[t] = load_plugin(HPSIM_GAIN_PLUGIN);
        // Meanwhile other threads look types up, as netlist loading does.
        EXPECT_NE(Registry::instance().find("plugintest.gain"), nullptr);
        EXPECT_FALSE(Registry::instance().all().empty());
      } catch (const std::exception& error) {
        errors[t] = error.what();
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(errors[t], "") << "thread " << t;
    EXPECT_EQ(types[t], std::vector<std::string>{"plugintest.gain"}) << "thread " << t;
  }
}

// A batch loads each variant's model once before its workers start, and so its plugins.
TEST(PluginLoader, AStudyLoadsItsVariantsPluginsBeforeAnyCaseRuns) {
  const fs::path folder =
      fs::temp_directory_path() / ("hpsim-plugin-study-" + std::to_string(::getpid()));
  fs::create_directories(folder / "lib");
  fs::create_symlink(HPSIM_GAIN_PLUGIN, folder / "lib" / "gain.so");
  std::ofstream(folder / "gain.yaml") << R"(plugins: [lib/gain.so]
components:
  wave: {type: signal.sine, amplitude: 1, frequency: 1 Hz}
  double: {type: plugintest.gain, gain: 2}
connections:
  - [wave.y, double.u]
outputs: {doubled: double.y}
)";
  std::ofstream(folder / "study.yaml") << R"(variants:
  - {name: gain, model: gain.yaml}
metrics: [{output: doubled}]
)";
  const Study study = load_study((folder / "study.yaml").string());
  load_variant_plugins(study);
  EXPECT_NE(Registry::instance().find("plugintest.gain"), nullptr);
  fs::remove_all(folder);
}

TEST(PluginLoader, AFolderIsNamedAsAFolder) {
  const fs::path folder =
      fs::temp_directory_path() / ("hpsim-plugin-folder-" + std::to_string(::getpid())) / "lib.so";
  fs::create_directories(folder);
  try {
    load_plugin(folder.string());
    ADD_FAILURE() << "a folder loaded as a plugin";
  } catch (const PluginError& error) {
    EXPECT_EQ(std::string(error.what()),
              "plugin '" + folder.string() +
                  "' is a folder; a plugin must be a shared library file (.so)");
  }
  fs::remove_all(folder.parent_path());
}

}  // namespace
}  // namespace hpsim
