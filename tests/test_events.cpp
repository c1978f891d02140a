// Zero crossings, sample hits and time events in the simulator.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/assembly/system.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

using EventRun = testing::SimulationRun;

EventRun simulate_text(const std::string& text) {
  return testing::simulate_text(text, "events.yaml");
}

// An integrator driven by a relay on its own output: a triangle wave between 0 and 1
// with slope +-1, switching exactly at t = 1, 2, 3, ...
constexpr const char* kRelayLoop = R"(
components:
  relay: {type: signal.relay, on_threshold: 1, off_threshold: 0, on_value: -1, off_value: 1}
  integral: {type: signal.integrator}
connections:
  - [relay.y, integral.u]
  - [integral.y, relay.u]
outputs: {x: integral.y, drive: relay.y}
simulation: {t_end: 6.5 s, output_interval: 50 ms, rtol: 1e-9, atol: 1e-9}
)";

TEST(ZeroCrossings, RelayLoopSwitchesAtTheExactTimes) {
  const EventRun run = simulate_text(kRelayLoop);
  EXPECT_EQ(run.statistics.zero_crossing_events, 6);
  double worst = 0.0;
  for (std::size_t i = 0; i < run.recorder.times.size(); ++i) {
    const double t = run.recorder.times[i];
    const double phase = std::fmod(t, 2.0);
    const double exact = phase <= 1.0 ? phase : 2.0 - phase;
    worst = std::max(worst, std::fabs(run.recorder.rows[i][0] - exact));
  }
  EXPECT_LT(worst, 1e-6);
}

// A zero-order hold samples a sine every 0.1 s; integrating the held value gives the
// rectangle-rule sum exactly.
constexpr const char* kSampledSine = R"(
components:
  wave: {type: signal.sine, amplitude: 1, frequency: 0.5 Hz}
  hold: {type: signal.sample_hold, period: 0.1 s}
  sum: {type: signal.integrator}
connections:
  - [wave.y, hold.u]
  - [hold.y, sum.u]
outputs: {held: hold.y, integral: sum.y}
simulation: {t_end: 2 s, output_interval: 25 ms, rtol: 1e-9, atol: 1e-10}
)";

TEST(SampleHits, ZeroOrderHoldHoldsTheSampleUntilTheNextHit) {
  const EventRun run = simulate_text(kSampledSine);
  EXPECT_EQ(run.statistics.sample_hits, 21);  // t = 0, 0.1, ..., 2 (t_end is sampled too)
  const double omega = 2.0 * M_PI * 0.5;
  for (std::size_t i = 0; i < run.recorder.times.size(); ++i) {
    const double t = run.recorder.times[i];
    const long k = static_cast<long>(std::floor(t / 0.1 + 1e-9));
    const long hit = std::min(k, 20L);
    EXPECT_NEAR(run.recorder.rows[i][0], std::sin(omega * 0.1 * hit), 1e-9) << "t = " << t;
    double integral = 0.0;
    for (long j = 0; j < k && j < 20; ++j) integral += 0.1 * std::sin(omega * 0.1 * j);
    if (k < 20) integral += (t - 0.1 * k) * std::sin(omega * 0.1 * k);
    EXPECT_NEAR(run.recorder.rows[i][1], integral, 1e-7) << "t = " << t;
  }
}

// A mass on a spring pushed by a constant force, directly or through a zero-order hold
// sampling it every 10 ms. Each hit holds what the hold held: nothing the DAE sees
// changes, so a hit is no restart, and the two runs are the same run.
std::string pushed_mass(bool through_hold) {
  return std::string(R"(
components:
  push: {type: signal.constant, value: 3}
  hold: {type: signal.sample_hold, period: 10 ms}
  force: {type: translational.force}
  ground: {type: translational.ground}
  spring: {type: translational.spring, stiffness: 100 N/m}
  damper: {type: translational.damper, damping: 0.4 N*s/m}
  body: {type: translational.mass, mass: 1 kg}
connections:
  - [ground.p, spring.a, damper.a]
  - [spring.b, damper.b, body.p, force.p]
)") +
         (through_hold ? "  - [push.y, hold.u]\n  - [hold.y, force.u]\n"
                       : "  - [push.y, force.u, hold.u]\n") +
         R"(outputs: {x: body.x, a: body.a}
simulation: {t_end: 2 s, output_interval: 5 ms, rtol: 1e-8, atol: 1e-10}
)";
}

TEST(SampleHits, AHitThatChangesNothingIsNoRestart) {
  const EventRun held = simulate_text(pushed_mass(true));
  const EventRun direct = simulate_text(pushed_mass(false));
  EXPECT_EQ(held.statistics.sample_hits, 201);
  EXPECT_EQ(held.statistics.restarts, direct.statistics.restarts);
  ASSERT_EQ(held.recorder.rows.size(), direct.recorder.rows.size());
  for (std::size_t i = 0; i < held.recorder.rows.size(); ++i) {
    EXPECT_NEAR(held.recorder.rows[i][0], direct.recorder.rows[i][0], 1e-7 * 0.03)
        << "t = " << held.recorder.times[i];
    EXPECT_NEAR(held.recorder.rows[i][1], direct.recorder.rows[i][1], 1e-6 * 3.0)
        << "t = " << held.recorder.times[i];
  }
}

// A step input is a time event: the solver stops at it, so the integral's kink sits
// exactly at t = 0.7 s even with loose tolerances.
constexpr const char* kStepIntoIntegrator = R"(
components:
  step: {type: signal.step, height: 2, time: 0.7 s}
  ramp: {type: signal.integrator}
connections:
  - [step.y, ramp.u]
outputs: {ramp: ramp.y}
simulation: {t_end: 1.5 s, output_interval: 0.1 s, rtol: 1e-4, atol: 1e-6}
)";

TEST(TimeEvents, StepInputRestartsTheSolverAtTheStep) {
  const EventRun run = simulate_text(kStepIntoIntegrator);
  EXPECT_GE(run.statistics.restarts, 1);
  for (std::size_t i = 0; i < run.recorder.times.size(); ++i) {
    const double t = run.recorder.times[i];
    EXPECT_NEAR(run.recorder.rows[i][0], 2.0 * std::max(0.0, t - 0.7), 1e-9) << "t = " << t;
  }
}

// A staircase y = floor(t / 0.1 s) whose time events come as floating-point arithmetic can
// give them: asked at the event it has just stopped at, it names that instant an ulp
// later (as the smoothed road steps once did).
class LateStaircase final : public ComponentBase<LateStaircase> {
 public:
  static constexpr const char* kDescription = "Test: a staircase whose events come an ulp late.";
  static constexpr double kTread = 0.1;
  explicit LateStaircase(Builder& b) {
    output_ = b.signal_output("y", "step count");
    b.time_events();
  }
  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(output_, S(std::floor(x.time() / kTread)));
  }
  double next_time_event(double t) const override {
    const double step = std::round(t / kTread) * kTread;
    if (t > 0.0 && step == t) return std::nextafter(t, kInfinity);
    return std::ceil(t / kTread) * kTread;
  }

 private:
  PortId output_;
};

TEST(TimeEvents, AnEventAtTheInstantJustHandledIsNotStoppedAtAgain) {
  static const bool registered = [] {
    testing::register_test_component<LateStaircase>("test.late_staircase", "tests/test_events.cpp");
    return true;
  }();
  (void)registered;
  const EventRun run = simulate_text(R"(
components:
  stairs: {type: test.late_staircase}
  sum: {type: signal.integrator}
connections:
  - [stairs.y, sum.u]
outputs: {sum: sum.y}
simulation: {t_end: 1.05 s, output_interval: 50 ms, rtol: 1e-8, atol: 1e-10}
)");
  // The integral of floor(t / 0.1) is 0.1 (j (j - 1) / 2) + j (t - 0.1 j), j = floor(t / 0.1).
  for (std::size_t i = 0; i < run.recorder.times.size(); ++i) {
    const double t = run.recorder.times[i], j = std::floor(t / 0.1 + 1e-9);
    EXPECT_NEAR(run.recorder.rows[i][0], 0.1 * j * (j - 1) / 2 + j * (t - 0.1 * j), 1e-6)
        << "t = " << t;
  }
  EXPECT_GE(run.statistics.restarts, 10);
}

// More than 100 switches in one run, each at its own instant: not chattering.
TEST(ZeroCrossings, ManySwitchesAtDistinctInstantsAreNotChattering) {
  std::string relay_loop = kRelayLoop;
  relay_loop.replace(relay_loop.find("t_end: 6.5 s"), 12, "t_end: 150.5 s");
  const EventRun run = simulate_text(relay_loop);
  EXPECT_EQ(run.statistics.zero_crossing_events, 150);
}

// A relay whose mode change cannot stop its own zero crossing: reported, not a hang.
constexpr const char* kChatteringRelay = R"(
components:
  level: {type: signal.constant, value: 1}
  relay: {type: signal.relay, on_threshold: 0.5, off_threshold: 0.4}
  clock: {type: signal.sine, amplitude: 1, frequency: 1 Hz}
  sum: {type: signal.integrator}
connections:
  - [clock.y, relay.u]
  - [relay.y, sum.u]
outputs: {x: sum.y}
simulation: {t_end: 2 s}
)";

TEST(ZeroCrossings, OrdinarySwitchingIsNotMistakenForChattering) {
  const EventRun run = simulate_text(kChatteringRelay);
  EXPECT_EQ(run.statistics.zero_crossing_events, 4);  // on and off once per period
}

}  // namespace
}  // namespace hpsim
