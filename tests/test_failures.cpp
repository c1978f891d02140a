// When integration fails, the error says when, what IDA reported, and who is to blame.
#include <gtest/gtest.h>

#include "framework/assembly/system.hpp"
#include "framework/core/registry.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {

// A volume whose flow equation breaks down (NaN) after a set time: stands for a
// component evaluated outside its domain.
class BreakingVolume final : public ComponentBase<BreakingVolume> {
 public:
  static constexpr const char* kDescription = "Test-only: a volume whose residual turns NaN.";
  explicit BreakingVolume(Builder& b) {
    break_time_ = b.real("break_time", "s", std::nullopt, Bounds::positive(), "when it breaks");
    port_ = b.port("a", Domain::kHydraulic, "fluid connection");
    b.uses_across_derivative(port_);
    b.across_start(port_, 1e5);
  }
  template <class S>
  void residual(Equations<S>& x) const {
    const S flow = 1e-12 * x.across_derivative(port_);
    x.add_through(port_, x.time() > break_time_ ? S(std::nan("")) : flow);
  }

 private:
  double break_time_ = 0.0;
  PortId port_;
};

}  // namespace hpsim

namespace hpsim {
namespace {

// Registered on first use, marked as not built-in so the component reference skips it.
void register_breaking_volume() {
  static const bool registered = [] {
    testing::register_test_component<BreakingVolume>("test.breaking_volume",
                                                     "tests/test_failures.cpp");
    return true;
  }();
  (void)registered;
}

std::string failure_message(const std::string& text) {
  register_breaking_volume();
  const Model model = load_model_from_string(text, "failing.yaml");
  System system(model);
  MemoryRecorder recorder;
  try {
    simulate(system, model.settings, recorder);
  } catch (const SimulationError& error) {
    return error.what();
  }
  ADD_FAILURE() << "the simulation did not fail";
  return {};
}

TEST(SimulationFailure, NonFiniteResidualNamesTheComponentAndTime) {
  const std::string message = failure_message(R"(
components:
  supply:  {type: hydraulic.pressure_source, pressure: 10 bar}
  orifice: {type: hydraulic.turbulent_orifice, diameter: 1 mm}
  chamber: {type: test.breaking_volume, break_time: 0.25 s}
connections:
  - [supply.a, orifice.a]
  - [orifice.b, chamber.a]
simulation: {t_end: 1 s}
)");
  EXPECT_NE(message.find("simulation failed at t = 0.25"), std::string::npos) << message;
  EXPECT_NE(message.find("non-finite residual"), std::string::npos) << message;
  EXPECT_NE(message.find("component 'chamber'"), std::string::npos) << message;
  EXPECT_NE(message.find("hint:"), std::string::npos) << message;
}

TEST(SimulationFailure, TooMuchWorkNamesIdaErrorAndTheLargestErrors) {
  const std::string message = failure_message(R"(
components:
  supply:  {type: hydraulic.pressure_source, pressure: 100 bar}
  orifice: {type: hydraulic.turbulent_orifice, diameter: 1 mm}
  chamber: {type: hydraulic.volume, volume: 1 L, p0: 1 bar}
connections:
  - [supply.a, orifice.a]
  - [orifice.b, chamber.a]
simulation: {t_end: 1 s, output_interval: 0.5 s, max_steps: 5}
)");
  EXPECT_NE(message.find("IDA_TOO_MUCH_WORK"), std::string::npos) << message;
  EXPECT_NE(message.find("largest weighted local errors"), std::string::npos) << message;
  EXPECT_NE(message.find("pressure at orifice.b, chamber.a"), std::string::npos) << message;
  EXPECT_NE(message.find("max_steps"), std::string::npos) << message;
}

}  // namespace
}  // namespace hpsim

namespace hpsim {
namespace {

TEST(SimulationFailure, AFloatingCircuitIsReportedAsSingularWithItsUnknowns) {
  // Two orifices in series and nothing else: no volume holds a pressure and nothing
  // imposes one, so the pressures' level is free.
  const std::string message = failure_message(R"(
components:
  o1: {type: hydraulic.orifice, diameter: 1 mm}
  o2: {type: hydraulic.orifice, diameter: 1 mm}
connections:
  - [o1.b, o2.a]
simulation: {t_end: 1 s}
)");
  EXPECT_NE(message.find("the Jacobian is singular (rank 2 of 3)"), std::string::npos) << message;
  EXPECT_NE(message.find("nothing fixes: pressure at o1.b, o2.a"), std::string::npos) << message;
  EXPECT_NE(message.find("no storage and nothing imposing its value"), std::string::npos)
      << message;
}

TEST(SimulationFailure, AWallTimeLimitStopsARunThatWouldTakeLonger) {
  const std::string message = failure_message(R"(
components:
  supply:  {type: hydraulic.pressure_source, pressure: 100 bar}
  orifice: {type: hydraulic.turbulent_orifice, diameter: 1 mm}
  chamber: {type: hydraulic.volume, volume: 1 L, p0: 1 bar}
connections:
  - [supply.a, orifice.a]
  - [orifice.b, chamber.a]
simulation: {t_end: 1000 s, output_interval: 1 us, max_rows: 2e9, rtol: 1e-12, max_wall: 0.1 s}
)");
  EXPECT_NE(message.find("wall-time limit of 0.1 s reached"), std::string::npos) << message;
}

}  // namespace
}  // namespace hpsim
