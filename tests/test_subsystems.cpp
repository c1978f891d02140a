// Subsystems: netlist files used as components.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "framework/assembly/system.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"

namespace hpsim {
namespace {

class Subsystems : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::temp_directory_path() /
                 ("hpsim_subsystems_" + std::to_string(::getpid()) + "_" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(directory_ / "parts");
    write("parts/spring_damper.yaml", R"(subsystem: spring_damper
parameters:
  k: 1000 N/m
  c: required
ports:
  top: [spring.b, damper.b]
  bottom: [spring.a, damper.a]
components:
  spring: {type: translational.spring, stiffness: $k}
  damper: {type: translational.damper, damping: $c}
outputs:
  force: spring.force
)");
    write("parts/corner.yaml", R"(subsystem: corner
parameters: {k: 2000 N/m}
ports:
  body: suspension.top
components:
  ground: {type: translational.ground}
  suspension: {subsystem: spring_damper.yaml, k: $k, c: 50 N*s/m}
connections:
  - [ground.p, suspension.bottom]
outputs:
  spring_force: suspension.force
)");
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (directory_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string error_of(const std::string& path, const LoadOptions& options = {}) {
    try {
      load_model(path, options);
    } catch (const ModelError& error) {
      return error.what();
    }
    ADD_FAILURE() << "loaded without error";
    return {};
  }

  std::filesystem::path directory_;
};

constexpr const char* kTwoCorners = R"(model: two_corners
components:
  front: {subsystem: parts/corner.yaml, k: 4000 N/m}
  rear: {subsystem: parts/corner.yaml}
  front_mass: {type: translational.mass, mass: 1 kg, x0: 0}
  rear_mass: {type: translational.mass, mass: 1 kg}
connections:
  - [front.body, front_mass.p]
  - [rear.body, rear_mass.p]
outputs:
  front_spring: front.spring_force
  front_damper: front.suspension.damper.force
  rear_position: rear_mass.x
simulation: {t_end: 1 s, output_interval: 0.1 s}
)";

TEST_F(Subsystems, InstancesExpandWithQualifiedNamesAndTheirOwnParameters) {
  const Model model = load_model(write("two_corners.yaml", kTwoCorners));
  std::vector<std::string> names;
  for (const auto& instance : model.components) names.push_back(instance.name);
  const std::vector<std::string> expected = {"front.ground",
                                             "front.suspension.spring",
                                             "front.suspension.damper",
                                             "rear.ground",
                                             "rear.suspension.spring",
                                             "rear.suspension.damper",
                                             "front_mass",
                                             "rear_mass"};
  EXPECT_EQ(names, expected);
  // The expanded model assembles and runs; the outputs resolve to the nested components.
  System system(model);
  MemoryRecorder recorder;
  simulate(system, model.settings, recorder);
  EXPECT_EQ(model.outputs[0].name, "front_spring");
  EXPECT_EQ(model.components[model.outputs[1].component].name, "front.suspension.damper");
}

TEST_F(Subsystems, ASubsystemPortJoinsItsInternalNetAndTheParents) {
  // spring.b and damper.b are the top port; the parent's mass joins them: one net.
  const Model model = load_model(write("two_corners.yaml", kTwoCorners));
  const int spring = model.find_component("front.suspension.spring");
  const int mass = model.find_component("front_mass");
  int shared = 0;
  for (const Net& net : model.nets) {
    bool has_spring = false, has_mass = false;
    for (const PortRef& ref : net.ports) {
      has_spring = has_spring || ref.component == spring;
      has_mass = has_mass || ref.component == mass;
    }
    shared += has_spring && has_mass ? 1 : 0;
  }
  EXPECT_EQ(shared, 1);
}

TEST_F(Subsystems, ASpringMassThroughTwoLevelsOscillatesAtTheRightFrequency) {
  // rear: k = 2000 N/m, c = 50 N*s/m, m = 1 kg, released 10 mm from rest.
  const std::string path = write("drop.yaml", R"(components:
  corner: {subsystem: parts/corner.yaml}
  mass: {type: translational.mass, mass: 1 kg, x0: 0.01 m}
connections:
  - [corner.body, mass.p]
outputs: {x: mass.x}
simulation: {t_end: 0.5 s, output_interval: 1 ms, rtol: 1e-9, atol: 1e-10}
)");
  // The spring starts at zero extension while the mass is at 10 mm: give it s0 by --set
  // on the nested component, which also tests qualified overrides.
  LoadOptions options;
  options.overrides = {{"corner.suspension.spring.s0", "0.01 m"}};
  const Model model = load_model(path, options);
  System system(model);
  MemoryRecorder recorder;
  simulate(system, model.settings, recorder);
  const double wn = std::sqrt(2000.0), zeta = 50.0 / (2.0 * std::sqrt(2000.0));
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  for (std::size_t i = 0; i < recorder.times.size(); i += 10) {
    const double t = recorder.times[i];
    const double exact =
        0.01 * std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
    EXPECT_NEAR(recorder.rows[i][0], exact, 1e-6) << t;
  }
}

TEST_F(Subsystems, AnErrorInsideNamesBothFiles) {
  write("parts/broken.yaml", R"(subsystem: broken
ports: {top: spring.b}
components:
  spring: {type: translational.spring, stiffness: 5 kg}
)");
  const std::string message = error_of(write("parent.yaml", R"(components:
  mass: {type: translational.mass, mass: 1 kg}
  suspension: {subsystem: parts/broken.yaml}
connections:
  - [suspension.top, mass.p]
)"));
  EXPECT_NE(message.find("parts/broken.yaml:4:51: component 'suspension.spring'"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("in subsystem 'suspension'"), std::string::npos) << message;
  EXPECT_NE(message.find("parent.yaml:3:3"), std::string::npos) << message;
}

TEST_F(Subsystems, UnknownAndMissingParametersAreLocatedAtTheInstance) {
  std::string message = error_of(write("p1.yaml", R"(components:
  sd: {subsystem: parts/spring_damper.yaml, c: 10 N*s/m, stiffnes: 5 N/m}
)"));
  EXPECT_NE(
      message.find("p1.yaml:2:68: subsystem 'sd' has no parameter 'stiffnes' (parameters: k, c)"),
      std::string::npos)
      << message;
  message = error_of(write("p2.yaml", R"(components:
  sd: {subsystem: parts/spring_damper.yaml}
)"));
  EXPECT_NE(message.find("p2.yaml:2:3: subsystem 'sd' needs parameter 'c'"), std::string::npos)
      << message;
}

TEST_F(Subsystems, UnknownPortAndOutputOfASubsystem) {
  std::string message = error_of(write("p3.yaml", R"(components:
  sd: {subsystem: parts/spring_damper.yaml, c: 1 N*s/m}
  m: {type: translational.mass, mass: 1 kg}
connections:
  - [sd.middle, m.p]
)"));
  EXPECT_NE(message.find("p3.yaml:5:6: subsystem 'sd'"), std::string::npos) << message;
  EXPECT_NE(message.find("has no port 'middle' (ports: bottom, top)"), std::string::npos)
      << message;
  message = error_of(write("p4.yaml", R"(components:
  sd: {subsystem: parts/spring_damper.yaml, c: 1 N*s/m}
outputs: {f: sd.tension}
)"));
  EXPECT_NE(message.find("subsystem 'sd'"), std::string::npos) << message;
  EXPECT_NE(message.find("has no output 'tension' (outputs: force)"), std::string::npos) << message;
}

TEST_F(Subsystems, AnOutputNamedLikeAComponentInsideIsTheOutput) {
  // models/controllers/excitation.yaml: output `command` is component `command`'s signal.
  write("parts/source.yaml", R"(subsystem: source
components:
  command: {type: signal.constant, value: 2.5}
outputs:
  command: command.y
)");
  const Model model = load_model(write("p6.yaml", R"(components:
  driver: {subsystem: parts/source.yaml}
outputs: {u: driver.command}
)"));
  ASSERT_EQ(model.outputs.size(), 1u);
  EXPECT_EQ(model.components[model.outputs[0].component].name, "driver.command");
  const std::string message = error_of(write("p7.yaml", R"(components:
  driver: {subsystem: parts/source.yaml}
outputs: {u: driver.missing}
)"));
  EXPECT_NE(message.find("subsystem 'driver'"), std::string::npos) << message;
  EXPECT_NE(message.find("has no output 'missing' (outputs: command)"), std::string::npos)
      << message;
}

TEST_F(Subsystems, ASubsystemThatIncludesItselfIsAnError) {
  write("parts/loop.yaml", R"(subsystem: loop
components:
  again: {subsystem: loop.yaml}
)");
  const std::string message =
      error_of(write("p5.yaml", "components:\n  x: {subsystem: parts/loop.yaml}\n"));
  EXPECT_NE(message.find("includes itself"), std::string::npos) << message;
}

TEST_F(Subsystems, SetOverridesASubsystemInstanceParameter) {
  // rear_mass launched at 0.1 m/s on the rear corner: with --set rear.k=9000 N/m it rings
  // at sqrt(9000 - (25)^2) rad/s, not at the default 2000 N/m's frequency.
  std::string text = kTwoCorners;
  text.replace(text.find("rear_mass: {type: translational.mass, mass: 1 kg}"),
               std::string("rear_mass: {type: translational.mass, mass: 1 kg}").size(),
               "rear_mass: {type: translational.mass, mass: 1 kg, v0: 0.1 m/s}");
  text.replace(text.find("output_interval: 0.1 s"), std::string("output_interval: 0.1 s").size(),
               "output_interval: 10 ms, rtol: 1e-9, atol: 1e-10");
  LoadOptions options;
  options.overrides = {{"rear.k", "9000 N/m"}};
  const Model model = load_model(write("two_corners.yaml", text), options);
  System system(model);
  MemoryRecorder recorder;
  simulate(system, model.settings, recorder);
  const double k = 9000.0, c = 50.0;
  const double wn = std::sqrt(k), zeta = c / (2.0 * wn), wd = wn * std::sqrt(1 - zeta * zeta);
  for (std::size_t i = 0; i < recorder.times.size(); ++i) {
    const double t = recorder.times[i];
    EXPECT_NEAR(recorder.rows[i][2], 0.1 / wd * std::exp(-zeta * wn * t) * std::sin(wd * t), 1e-7)
        << t;
  }
}

}  // namespace
}  // namespace hpsim
