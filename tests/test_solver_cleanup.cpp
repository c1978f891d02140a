// A solve or a run that fails part-way, on a component's exception carried out of a SUNDIALS
// callback or on a non-finite residual, frees every SUNDIALS object it made (contexts, IDA and
// KINSOL memory, vectors, matrices, linear solvers). In the sanitized build LeakSanitizer
// checks each test's process at its exit; in the others the heap in use must not grow over
// repeated failures.
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/dual.hpp"
#include "framework/core/registry.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "solvers/static_equilibrium.hpp"
#include "tests/simulation_run.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define HPSIM_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HPSIM_TEST_SANITIZED 1
#endif
#endif

namespace hpsim {

// A linear spring between flanges a and b that fails once its deflection leaves +-limit:
// it throws (a table with no entry there) or gives a NaN tension.
//   ds/dt = v_b - v_a,  T = k s + f0
class FailingSpring final : public ComponentBase<FailingSpring> {
 public:
  static constexpr const char* kDescription =
      "Test-only: a spring that throws or gives NaN once |s| > limit.";
  explicit FailingSpring(Builder& b) {
    stiffness_ = b.real("stiffness", "N/m", std::nullopt, Bounds::positive(), "stiffness k");
    preload_ = b.real("preload", "N", 0.0, Bounds::any(), "tension f0 at zero deflection");
    limit_ = b.real("limit", "m", std::nullopt, Bounds::positive(), "where it fails");
    gives_nan_ = b.choice("fails", {"throw", "nan"}, "throw", "how it fails") == "nan";
    a_ = b.port("a", Domain::kTranslational, "flange a");
    b_ = b.port("b", Domain::kTranslational, "flange b");
    deflection_ = b.differential("s", "m", 0.0, 0.01, "deflection from the free length");
    b.free_at_rest(deflection_);
  }

  template <class S>
  void residual(Equations<S>& x) const {
    S tension = stiffness_ * x.value(deflection_) + preload_;
    if (std::fabs(value_of(x.value(deflection_))) > limit_) {
      if (!gives_nan_) throw std::runtime_error("no table entry beyond the limit");
      tension = S(std::nan(""));
    }
    x.add_through(a_, -tension);
    x.add_through(b_, tension);
    x.set_residual(deflection_, x.derivative(deflection_) - (x.across(b_) - x.across(a_)));
  }

 private:
  double stiffness_ = 0.0, preload_ = 0.0, limit_ = 0.0;
  bool gives_nan_ = false;
  PortId a_, b_;
  VarId deflection_;
};

namespace {

void register_failing_spring() {
  static const bool registered = [] {
    testing::register_test_component<FailingSpring>("test.failing_spring",
                                                    "tests/test_solver_cleanup.cpp");
    return true;
  }();
  (void)registered;
}

// 2 kg hanging on the failing spring (k = 1000 N/m): at rest it is 19.6 mm long, and falling
// from s = 0 it passes the 10 mm limit at about 45 ms.
Model hanging_mass(const std::string& spring, const std::string& simulation,
                   const std::string& trim = "") {
  register_failing_spring();
  return load_model_from_string(
      "parameters: {f: 0 N}\n"
      "components:\n"
      "  ground: {type: translational.ground}\n"
      "  spring: {type: test.failing_spring, stiffness: 1000 N/m, limit: 10 mm" +
          spring +
          "}\n"
          "  mass: {type: translational.mass, mass: 2 kg, gravity: true}\n"
          "connections:\n"
          "  - [ground.p, spring.a]\n"
          "  - [spring.b, mass.p]\n"
          "outputs: {x: mass.x, s: spring.s}\n" +
          trim + "simulation: {" + simulation + "}\n",
      "failing_spring.yaml");
}

// The message of the SimulationError `fail` throws.
std::string failure(const std::function<void()>& fail) {
  try {
    fail();
  } catch (const SimulationError& error) {
    return error.what();
  }
  ADD_FAILURE() << "it did not fail";
  return {};
}

#ifdef HPSIM_TEST_SANITIZED
// LeakSanitizer checks the process at its exit, after the failure each test has run; the
// sanitizer's allocator is not malloc's, so the heap count below would tell nothing.
void expect_no_growth(const std::function<void()>&) {}
#else
// Bytes of heap in use on the main arena.
std::size_t heap_in_use() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;
}

// Fails `fail` many times, in two rounds. A failure that leaves anything allocated, even
// only a SUNDIALS context (about 270 bytes), grows the heap in use by tens of kilobytes in
// each round; without a leak it moves by a few kilobytes at most, and not in every round
// (the allocator's caches). The first failures are not counted: what they allocate once
// (formatting, static caches) stays.
void expect_no_growth(const std::function<void()>& fail) {
  constexpr int kWarmUp = 5, kRepeats = 100;
  constexpr std::size_t kSlack = 8192;  // bytes over a round
  for (int i = 0; i < kWarmUp; ++i) failure(fail);
  std::size_t least_growth = std::numeric_limits<std::size_t>::max();
  for (int round = 0; round < 2; ++round) {
    const std::size_t before = heap_in_use();
    for (int i = 0; i < kRepeats; ++i) failure(fail);
    const std::size_t after = heap_in_use();
    least_growth = std::min(least_growth, after > before ? after - before : 0);
  }
  EXPECT_LE(least_growth, kSlack) << least_growth / kRepeats << " bytes per failure";
}
#endif

TEST(SolverCleanup, AStaticEquilibriumSolveThatThrowsInsideKinsolFreesWhatItMade) {
  const Model model = hanging_mass("", "t_end: 1 s, start: equilibrium");
  System system(model);
  const auto fail = [&] {
    std::vector<double> y = system.start_y();
    solve_static_equilibrium(system, 0.0, y);
  };
  const std::string message = failure(fail);
  EXPECT_NE(message.find("static equilibrium: component 'spring'"), std::string::npos) << message;
  EXPECT_NE(message.find("no table entry beyond the limit"), std::string::npos) << message;
  expect_no_growth(fail);
}

TEST(SolverCleanup, ATrimmedSettleThatThrowsInsideKinsolFreesWhatItMade) {
  // The trim asks for a rest beyond the limit: the settle's steps move the spring past it.
  const Model model = hanging_mass(", preload: $f", "t_end: 1 s, start: settle",
                                   "trim: {unknowns: [f], targets: {spring.s: 20 mm}}\n");
  System system(model);
  const auto fail = [&] {
    std::vector<double> y = system.start_y();
    solve_trimmed_rest(system, 0.0, model.settings.settle_time, model.settings.settle_damping, y);
  };
  const std::string message = failure(fail);
  EXPECT_NE(message.find("trim: component 'spring'"), std::string::npos) << message;
  expect_no_growth(fail);
}

TEST(SolverCleanup, ARunWhoseStartSolveThrowsFreesWhatTheIntegratorMadeBefore) {
  // The integrator has its context and vectors when the static solve throws.
  const Model model = hanging_mass("", "t_end: 1 s, start: equilibrium");
  const auto fail = [&] {
    System system(model);
    MemoryRecorder recorder;
    simulate(system, model.settings, recorder);
  };
  const std::string message = failure(fail);
  EXPECT_NE(message.find("static equilibrium: component 'spring'"), std::string::npos) << message;
  expect_no_growth(fail);
}

TEST(SolverCleanup, ARunThatThrowsInsideIdaFreesWhatItMade) {
  for (const char* solver : {"dense", "klu"}) {
    const Model model = hanging_mass("", std::string("t_end: 1 s, linear_solver: ") + solver);
    const auto fail = [&] {
      System system(model);
      MemoryRecorder recorder;
      simulate(system, model.settings, recorder);
    };
    const std::string message = failure(fail);
    EXPECT_NE(message.find("no table entry beyond the limit"), std::string::npos) << message;
    EXPECT_NE(message.find("the last accepted step was at t = 0.04"), std::string::npos) << message;
    expect_no_growth(fail);
  }
}

TEST(SolverCleanup, ARunThatFailsOnANonFiniteResidualFreesWhatItMade) {
  // IDA gives up on the NaN; the diagnosis makes vectors of its own (the local errors).
  const Model model = hanging_mass(", fails: nan", "t_end: 1 s, max_steps: 500");
  const auto fail = [&] {
    System system(model);
    MemoryRecorder recorder;
    simulate(system, model.settings, recorder);
  };
  const std::string message = failure(fail);
  EXPECT_NE(message.find("non-finite residual"), std::string::npos) << message;
  EXPECT_NE(message.find("component 'spring'"), std::string::npos) << message;
  expect_no_growth(fail);
}

}  // namespace
}  // namespace hpsim
