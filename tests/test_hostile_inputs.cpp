// Hostile and absurd inputs: chains, nestings and numbers far beyond any real model, files
// that are not netlists, and signals while loading. Each is a located ModelError, or the
// model it describes, never a crash, a hang or an undefined value; the CLI's check stops
// on SIGINT and SIGTERM.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "framework/core/interruption.hpp"
#include "framework/netlist/netlist.hpp"
#include "tests/temporary_folder.hpp"

namespace hpsim {
namespace {

namespace fs = std::filesystem;

// Ground and a mass whose value is `mass`; `extra` follows at the top level.
std::string mass_netlist(const std::string& mass, const std::string& extra = "") {
  return "components:\n"
         "  ground: {type: translational.ground}\n"
         "  body: {type: translational.mass, mass: " +
         mass +
         "}\n"
         "connections:\n"
         "  - [ground.p, body.p]\n" +
         extra;
}

// The ModelError that loading `text` throws ("" and a failure if none).
ModelError load_error(const std::string& text, const LoadOptions& options = {},
                      const std::string& path = "net.yaml") {
  try {
    load_model_from_string(text, path, options);
  } catch (const ModelError& error) {
    return error;
  }
  ADD_FAILURE() << "no ModelError for:\n" << text.substr(0, 300);
  return ModelError(SourceLocation{}, "");
}

// Checks the error of `text` is at `line`:`column` and says each of `words`.
void expect_error(const std::string& text, int line, int column,
                  const std::vector<std::string>& words, const LoadOptions& options = {}) {
  const ModelError error = load_error(text, options);
  EXPECT_EQ(error.where().line, line) << error.what();
  EXPECT_EQ(error.where().column, column) << error.what();
  for (const std::string& word : words) {
    EXPECT_NE(error.message().find(word), std::string::npos)
        << "no '" << word << "' in: " << error.what();
  }
}

// A fresh folder for the test's files, removed afterwards.
class HostileFiles : public hpsim::testing::TemporaryFolderTest {
 protected:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path path = folder_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // sub0.yaml .. sub<depth-1>.yaml, each holding the next; the last holds a mass. The
  // top netlist, model.yaml, holds sub0 at nesting level 1, so sub<k> is at level k+1.
  fs::path nested_subsystems(std::size_t depth) const {
    for (std::size_t k = 0; k < depth; ++k) {
      write("sub" + std::to_string(k) + ".yaml",
            k + 1 < depth ? "ports: {p: inner.p}\ncomponents:\n  inner: {subsystem: sub" +
                                std::to_string(k + 1) + ".yaml}\n"
                          : "ports: {p: m.p}\ncomponents:\n  m: {type: translational.mass, mass: "
                            "1 kg}\n");
    }
    return write("model.yaml",
                 "components:\n  ground: {type: translational.ground}\n  top: {subsystem: "
                 "sub0.yaml}\nconnections:\n  - [ground.p, top.p]\n");
  }
};

TEST(HostileInputs, ALongParameterCycleNamesItsEnds) {
  // Evaluated recursively, 7000 links overflowed the stack.
  constexpr int kLinks = 7000;
  std::string parameters = "parameters:\n";
  for (int i = 0; i < kLinks; ++i) {
    parameters += "  p" + std::to_string(i) + ": $p" + std::to_string((i + 1) % kLinks) + "\n";
  }
  const ModelError error = load_error(parameters + mass_netlist("$p0"));
  EXPECT_EQ(error.where().line, 2) << error.what();
  EXPECT_NE(error.message().find("parameter 'p0' depends on itself: $p0 -> $p1 -> $p2 -> $p3 -> "
                                 "[6993 more] -> $p6997 -> $p6998 -> $p6999 -> $p0"),
            std::string::npos)
      << error.what();
  EXPECT_LT(error.message().size(), 300u) << error.what();
}

TEST(HostileInputs, AWordPassesThroughAChainOfAnyLength) {
  // A chain of more than 100 `$` references lost its word.
  std::string parameters = "parameters:\n";
  for (int i = 0; i < 150; ++i) {
    parameters += "  w" + std::to_string(i) + ": $w" + std::to_string(i + 1) + "\n";
  }
  parameters += "  w150: sine\n";
  const Model model = load_model_from_string(parameters + R"(components:
  drive: {type: translational.prescribed_motion, kind: $w0, amplitude: 1 mm, frequency: 1 Hz}
  body: {type: translational.mass, mass: 1 kg}
connections:
  - [drive.p, body.p]
)",
                                             "net.yaml");
  EXPECT_EQ(model.components.size(), 2u);
}

TEST_F(HostileFiles, SubsystemsNestedDeeperThanTheLimitAreRefused) {
  // 2500 levels overflowed the stack.
  const fs::path model = nested_subsystems(2500);
  try {
    load_model(model.string());
    ADD_FAILURE() << "no error";
  } catch (const ModelError& error) {
    const std::string message = error.message();
    EXPECT_EQ(error.where().file, (folder_ / "sub255.yaml").string()) << message;
    EXPECT_EQ(error.where().line, 3) << message;
    EXPECT_NE(message.find("subsystem 'inner' would be nested 257 levels deep, more than the "
                           "limit of 256"),
              std::string::npos)
        << message;
    for (const char* link : {"model.yaml -> ", "sub0.yaml -> ", "sub1.yaml -> ", "[250 more]",
                             "sub255.yaml -> ", "sub256.yaml"}) {
      EXPECT_NE(message.find(link), std::string::npos) << "no '" << link << "' in " << message;
    }
    // The enclosing subsystems: the innermost and outermost four, the rest summed up.
    EXPECT_NE(message.find("... in 248 more enclosing subsystems"), std::string::npos) << message;
    EXPECT_NE(message.find("in subsystem 'top' ("), std::string::npos) << message;
    EXPECT_LT(message.size(), 4000u) << message;
  }
}

TEST_F(HostileFiles, SubsystemsNestedToTheLimitLoad) {
  const Model model = load_model(nested_subsystems(256).string());
  ASSERT_EQ(model.components.size(), 2u);
  EXPECT_EQ(model.components[1].name.size(), std::string("top").size() + 255 * 6 + 2);
}

// Enough for loading a small model, a recursion as deep as the input aside; the
// sanitizers make every frame larger.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kSmallStackBytes = std::size_t{1} << 20;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr std::size_t kSmallStackBytes = std::size_t{1} << 20;
#else
constexpr std::size_t kSmallStackBytes = std::size_t{96} << 10;
#endif
#else
constexpr std::size_t kSmallStackBytes = std::size_t{96} << 10;
#endif

// Runs `work` on a thread with a small stack, so that a recursion as deep as its input
// overflows it at a size a test can afford.
void on_small_stack(const std::function<void()>& work) {
  pthread_attr_t attributes;
  pthread_attr_init(&attributes);
  pthread_attr_setstacksize(&attributes, kSmallStackBytes);
  pthread_t thread;
  auto body = [](void* argument) -> void* {
    (*static_cast<const std::function<void()>*>(argument))();
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&thread, &attributes, body, const_cast<std::function<void()>*>(&work)),
            0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attributes);
}

TEST_F(HostileFiles, AChainOfSubsystemPortsMergesItsNetsWithoutRecursion) {
  // Each link's own net, then the net joining it to the next: merged through a union-find
  // whose recursive find went as deep as the chain.
  write("link.yaml", R"(ports: {a: m.p, b: m.p}
components:
  m: {type: translational.mass, mass: 1 kg}
  n: {type: translational.mass, mass: 1 kg}
connections:
  - [m.p, n.p]
)");
  constexpr int kLinks = 5000;
  std::string top = "components:\n  ground: {type: translational.ground}\n";
  std::string nets = "connections:\n  - [ground.p, l0.a]\n";
  for (int i = 0; i < kLinks; ++i) {
    top += "  l" + std::to_string(i) + ": {subsystem: link.yaml}\n";
    if (i + 1 < kLinks) {
      nets += "  - [l" + std::to_string(i) + ".b, l" + std::to_string(i + 1) + ".a]\n";
    }
  }
  const fs::path model = write("model.yaml", top + nets);
  std::size_t nets_loaded = 0;
  on_small_stack([&] { nets_loaded = load_model(model.string()).nets.size(); });
  EXPECT_EQ(nets_loaded, 1u);
}

TEST_F(HostileFiles, ASubsystemThatIncludesItselfThroughALinkIsACycle) {
  // loop/self.yaml, loop/loop/self.yaml, ... are different paths to one file.
  fs::create_directory_symlink(".", folder_ / "loop");
  write("self.yaml", "ports: {p: inner.p}\ncomponents:\n  inner: {subsystem: loop/self.yaml}\n");
  const fs::path model = write("model.yaml",
                               "components:\n  ground: {type: translational.ground}\n  top: "
                               "{subsystem: self.yaml}\nconnections:\n  - [ground.p, top.p]\n");
  try {
    load_model(model.string());
    ADD_FAILURE() << "no error";
  } catch (const ModelError& error) {
    EXPECT_EQ(error.where().file, (folder_ / "self.yaml").string()) << error.what();
    EXPECT_NE(error.message().find(
                  "subsystem 'inner' includes itself: " + (folder_ / "loop/self.yaml").string() +
                  " is already being loaded (as " + (folder_ / "self.yaml").string() + ")"),
              std::string::npos)
        << error.what();
  }
}

TEST(HostileInputs, DeeplyNestedYamlIsALocatedError) {
  // yaml-cpp stops at its nesting limit, with the message "bad file", located where its
  // scanner had got to: the end of the line.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  expect_error("components: " + deep + "\n", 1, 200013, {"YAML nested deeper than 500 levels"});
}

TEST(HostileInputs, ADeeplyNestedExpressionHasAShortMessage) {
  // The message quoted the whole 200000-character value.
  const std::string deep = std::string(100000, '(') + "1 kg" + std::string(100000, ')');
  const ModelError error = load_error(mass_netlist("\"" + deep + "\""));
  EXPECT_NE(error.message().find("expression is nested too deeply (limit 200)"), std::string::npos)
      << error.message().substr(0, 500);
  EXPECT_NE(error.message().find("... (200004 characters)"), std::string::npos)
      << error.message().substr(0, 500);
  EXPECT_LT(error.message().size(), 400u) << error.message().substr(0, 500);
}

TEST(HostileInputs, IntegerSettingsAreWholeNumbersInRange) {
  // max_steps: 1e30 was converted to an integer it does not fit (undefined behaviour).
  const std::string whole =
      "simulation 'max_steps' must be a whole number from 1 to "
      "9007199254740992";
  expect_error(mass_netlist("1 kg", "simulation: {max_steps: 1e30}\n"), 6, 25,
               {whole, "1e+30 is beyond the largest integer that is exact"});
  expect_error(mass_netlist("1 kg", "simulation: {max_steps: 2.5}\n"), 6, 25,
               {whole, "2.5 is not a whole number"});
  expect_error(mass_netlist("1 kg", "simulation: {max_steps: 0}\n"), 6, 25,
               {whole, "0 is less than 1"});
  expect_error(mass_netlist("1 kg", "simulation: {max_steps: -1e300}\n"), 6, 25, {whole});
  expect_error(mass_netlist("1 kg", "simulation: {max_rows: 1e20}\n"), 6, 24,
               {"simulation 'max_rows' must be a whole number", "1e+20 is beyond"});
  // Through a parameter that --set gives, the message names it.
  LoadOptions options;
  options.overrides = {{"steps", "1e30"}};
  expect_error(
      "parameters: {steps: 10}\n" + mass_netlist("1 kg", "simulation: {max_steps: \"$steps\"}\n"),
      7, 26, {whole, "(with --set steps=1e30)"}, options);
  const Model model = load_model_from_string(
      mass_netlist("1 kg", "simulation: {max_steps: 9e15, max_rows: 1e9}\n"), "net.yaml");
  EXPECT_EQ(model.settings.max_steps, 9'000'000'000'000'000LL);
  EXPECT_EQ(model.settings.max_rows, 1e9);
}

TEST(HostileInputs, IntegerParametersAreWholeNumbersInRange) {
  const auto chamber = [](const std::string& ports) {
    return "components:\n  c: {type: hydraulic.chamber, volume: 1 L, ports: " + ports + "}\n";
  };
  const std::string expected =
      "component 'c' (hydraulic.chamber): parameter 'ports': expected an "
      "integer, got '";
  expect_error(chamber("1e30"), 2, 52,
               {expected + "1e30': 1e+30 is beyond the largest integer that is exact"});
  expect_error(chamber("2.5"), 2, 52, {expected + "2.5': 2.5 is not a whole number"});
  expect_error(chamber("3 m"), 2, 52, {expected + "3 m': it has dimension m"});
  expect_error(chamber("[1, 2]"), 2, 52, {"parameter 'ports': expected an integer"});
  expect_error(chamber("123456789"), 2, 52,
               {"value 123456789 is out of bounds: must be in [1, 8]"});
}

TEST(HostileInputs, TooManyOutputRowsAreRefusedBeforeTheRun) {
  // These loaded, and a run wrote rows until the disk was full.
  expect_error(mass_netlist("1 kg", "simulation: {output_interval: 1e-300 s}\n"), 6, 31,
               {"the run would write 1e+300 output rows ((t_end 1 s - t_start 0 s) / "
                "output_interval 1e-300 s + 1), more than max_rows (100000000)"});
  expect_error(mass_netlist("1 kg", "simulation: {t_end: 1e12 s, output_interval: 1 ms}\n"), 6, 46,
               {"1e+15 output rows"});
  expect_error(mass_netlist("1 kg",
                            "simulation: {t_end: 1e308 s, t_start: -1e308 s, "
                            "output_interval: 1e-300 s}\n"),
               6, 66, {"more than 1e308 output rows"});
  expect_error(mass_netlist("1 kg", "simulation: {max_rows: 100}\n"), 6, 24,
               {"501 output rows", "more than max_rows (100)"});
  LoadOptions long_run;
  long_run.t_end = 1e9;
  const ModelError error =
      load_error(mass_netlist("1 kg", "simulation: {output_interval: 1 s}\n"), long_run);
  EXPECT_EQ(error.where().file, "--t-end 1e+09 s") << error.what();
  EXPECT_NE(error.message().find("1e+09 output rows"), std::string::npos) << error.what();
  // Exactly at the limit is allowed.
  const Model model = load_model_from_string(
      mass_netlist("1 kg", "simulation: {t_end: 1 s, output_interval: 0.01 s, max_rows: 101}\n"),
      "net.yaml");
  EXPECT_EQ(model.settings.max_rows, 101);
}

TEST(HostileInputs, OnViolationIsWarnOrError) {
  const auto policy = [](const std::string& settings, bool strict) {
    LoadOptions options;
    options.strict = strict;
    return load_model_from_string(mass_netlist("1 kg", settings), "net.yaml", options)
        .settings.on_violation;
  };
  EXPECT_EQ(policy("", false), ViolationPolicy::kWarn);
  EXPECT_EQ(policy("simulation: {on_violation: warn}\n", false), ViolationPolicy::kWarn);
  EXPECT_EQ(policy("simulation: {on_violation: error}\n", false), ViolationPolicy::kError);
  EXPECT_EQ(policy("", true), ViolationPolicy::kError);
  EXPECT_EQ(policy("simulation: {on_violation: warn}\n", true), ViolationPolicy::kError);
  expect_error(mass_netlist("1 kg", "simulation: {on_violation: stop}\n"), 6, 28,
               {"on_violation must be 'warn'", "or 'error'", "not 'stop'"});
  expect_error(mass_netlist("1 kg", "simulation: {on_violation: [warn]}\n"), 6, 28,
               {"on_violation must be 'warn'"});
}

TEST(HostileInputs, NonFiniteValuesSayWhatOverflowed) {
  // These said "must be > 0" and "expression evaluates to a non-finite value".
  expect_error(mass_netlist("1 kg", "fluid: {bulk_modulus: 1e308}\n"), 6, 23,
               {"fluid 'bulk_modulus': 1e+308 Pa is out of range: must be in (0, 1e+300]"});
  expect_error(mass_netlist("1 kg", "fluid: {bulk_modulus: 1e308 GPa}\n"), 6, 29,
               {"fluid 'bulk_modulus': 1e308 GPa overflows: it is about 1e+317 kg*m^-1*s^-2 in SI "
                "units, beyond the largest finite number (1.8e+308)"});
  expect_error(mass_netlist("sqrt(-1) kg"), 3, 42,
               {"parameter 'mass': sqrt(-1) is not a number (NaN) in 'sqrt(-1) kg'"});
  expect_error("parameters: {big: 1e200 kg}\n" + mass_netlist("$big * $big / 1 kg"), 4, 47,
               {"1e+200 kg * 1e+200 kg overflows: it is about 1e+400 kg^2"});
  expect_error(mass_netlist("exp(1000) kg"), 3, 42, {"exp(1000) overflows: it is about 1.97e+434"});
}

TEST_F(HostileFiles, FilesThatAreNotNetlistsAreRefused) {
  const std::string not_regular = "is not a regular file (a directory, a device or a FIFO)";
  for (const fs::path& path : {fs::path("/dev/zero"), folder_}) {
    try {
      load_model(path.string());
      ADD_FAILURE() << "no error for " << path;
    } catch (const ModelError& error) {
      EXPECT_EQ(error.where().file, path.string());
      EXPECT_NE(error.message().find("the netlist file '" + path.string() + "' " + not_regular),
                std::string::npos)
          << error.what();
    }
  }
  // Sparse: no disk space taken.
  const fs::path huge = folder_ / "huge.yaml";
  std::ofstream(huge).close();
  fs::resize_file(huge, (std::uintmax_t{16} << 20) + 1);
  try {
    load_model(huge.string());
    ADD_FAILURE() << "no error";
  } catch (const ModelError& error) {
    EXPECT_NE(error.message().find("is 16 MiB, more than the limit of 16 MiB for a YAML file"),
              std::string::npos)
        << error.what();
  }
  // A subsystem or parameter file that is not a file is refused where it is named.
  fs::create_directory(folder_ / "folder.yaml");
  const fs::path model =
      write("model.yaml", mass_netlist("1 kg", "") + "include_parameters: folder.yaml\n");
  try {
    load_model(model.string());
    ADD_FAILURE() << "no error";
  } catch (const ModelError& error) {
    EXPECT_EQ(error.where().file, model.string()) << error.what();
    EXPECT_EQ(error.where().line, 6) << error.what();
    EXPECT_NE(error.message().find("the parameter file '" + (folder_ / "folder.yaml").string() +
                                   "' " + not_regular),
              std::string::npos)
        << error.what();
  }
}

TEST(HostileInputs, AnInterruptionStopsLoading) {
  request_interruption(SIGTERM);
  try {
    load_model_from_string(mass_netlist("1 kg"), "net.yaml");
    ADD_FAILURE() << "loaded";
  } catch (const InterruptedError& error) {
    EXPECT_STREQ(error.what(), "interrupted by signal 15 while loading net.yaml");
  }
  clear_interruption();
}

// The CLI as a child process, for signals and inputs that would hang it.
struct Child {
  int status = 0;
  bool exited = false;   // by itself, within the time allowed
  double seconds = 0.0;  // from the signal (or the start) to its end
};

// Runs `hpsim arguments...` with its stderr to `err`; after `delay` sends `signal_number`
// (0: none), then waits at most `limit` seconds before killing it.
Child run_cli(const std::vector<std::string>& arguments, const fs::path& err, double delay,
              int signal_number, double limit) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    std::vector<char*> argv{const_cast<char*>(HPSIM_CLI_PATH)};
    for (const std::string& argument : arguments)
      argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    ::execv(HPSIM_CLI_PATH, argv.data());
    ::_exit(127);
  }
  using Clock = std::chrono::steady_clock;
  std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  const Clock::time_point start = Clock::now();
  if (signal_number != 0) ::kill(pid, signal_number);
  Child child;
  while (std::chrono::duration<double>(Clock::now() - start).count() < limit) {
    if (::waitpid(pid, &child.status, WNOHANG) == pid) {
      child.exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  child.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (!child.exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &child.status, 0);
  }
  return child;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Signalled 0.5 s into loading `model`, `hpsim check` exits with 128 + the signal within
// a second or two.
void expect_check_stops(const fs::path& model, const fs::path& err) {
  for (const int signal_number : {SIGINT, SIGTERM}) {
    const Child child = run_cli({"check", model.string()}, err, 0.5, signal_number, 10.0);
    ASSERT_TRUE(child.exited) << "still running 10 s after signal " << signal_number;
    ASSERT_TRUE(WIFEXITED(child.status)) << "killed by signal " << WTERMSIG(child.status);
    EXPECT_EQ(WEXITSTATUS(child.status), 128 + signal_number) << read_file(err);
    EXPECT_LT(child.seconds, 2.0) << "signal " << signal_number;
    EXPECT_NE(read_file(err).find("interrupted by signal " + std::to_string(signal_number)),
              std::string::npos)
        << read_file(err);
    std::cout << "  check stopped " << child.seconds << " s after signal " << signal_number << "\n";
  }
}

TEST_F(HostileFiles, CheckStopsOnSigintAndSigtermWhileLoadingManySubsystems) {
  // 2000 instances of a subsystem of 5000 parameters: a legal netlist that takes minutes
  // to load in little memory.
  std::string parameters = "parameters:\n";
  for (int i = 0; i < 5000; ++i) parameters += "  q" + std::to_string(i) + ": 1 kg\n";
  write("heavy.yaml", parameters +
                          "ports: {p: m.p}\ncomponents:\n"
                          "  m: {type: translational.mass, mass: $q0}\n");
  std::string top = "components:\n  ground: {type: translational.ground}\n";
  std::string net = "connections:\n  - [ground.p";
  for (int i = 0; i < 2000; ++i) {
    top += "  h" + std::to_string(i) + ": {subsystem: heavy.yaml}\n";
    net += ", h" + std::to_string(i) + ".p";
  }
  expect_check_stops(write("model.yaml", top + net + "]\n"), folder_ / "err.txt");
}

TEST_F(HostileFiles, CheckStopsOnSigintAndSigtermWhileParsingALargeNetlist) {
  // 15 MiB, just under the size limit: seconds of parsing.
  std::string text = "parameters:\n";
  for (int i = 0; text.size() < (std::size_t{15} << 20); ++i) {
    text += "  p" + std::to_string(i) + ": " + std::to_string(i) + " kg\n";
  }
  expect_check_stops(write("model.yaml", text + mass_netlist("1 kg")), folder_ / "err.txt");
}

TEST_F(HostileFiles, CheckRefusesDevicesAndFifos) {
  // /dev/zero grew without end and a FIFO blocked the open.
  const fs::path fifo = folder_ / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  for (const fs::path& path : {fs::path("/dev/zero"), fifo}) {
    const Child child = run_cli({"check", path.string()}, folder_ / "err.txt", 0.0, 0, 10.0);
    ASSERT_TRUE(child.exited) << path << ": still running after 10 s";
    ASSERT_TRUE(WIFEXITED(child.status));
    EXPECT_EQ(WEXITSTATUS(child.status), 1);
    EXPECT_NE(read_file(folder_ / "err.txt").find("is not a regular file"), std::string::npos)
        << read_file(folder_ / "err.txt");
  }
}

}  // namespace
}  // namespace hpsim
