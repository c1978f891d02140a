// Tests of the relief valve: its Jacobian, and its steady states against hand results.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/assembly/system.hpp"
#include "framework/core/testing.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"

namespace {

const std::map<std::string, std::string> kValve = {
    {"seat_diameter", "6 mm"}, {"cracking_pressure", "100 bar"}, {"spring_stiffness", "20 kN/m"}};

TEST(ReliefValve, JacobianMatchesFiniteDifferences) {
  hpsim::ComponentHarness valve("hydraulic.relief_valve", kValve);
  const int inlet = valve.port_slot("inlet");
  const int outlet = valve.port_slot("outlet");
  const int lift = valve.variable_slot("x");
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    valve.randomize(seed);
    valve.y[inlet] = 80e5 + 2e5 * seed;  // from closed to wide open
    valve.y[outlet] = 1e5;
    valve.y[lift] = -1e-4 + 1.6e-4 * seed;  // seated, lifting, on the stop
    EXPECT_LT(valve.jacobian_error(), 1e-5) << "seed " << seed;
  }
}

// Steady state with the inlet held at `inlet`: returns {lift, flow}.
std::pair<double, double> steady_state(const std::string& inlet) {
  const std::string netlist = R"(
components:
  supply: {type: hydraulic.pressure_source, pressure: )" +
                              inlet + R"(}
  relief: {type: hydraulic.relief_valve, seat_diameter: 6 mm, cracking_pressure: 100 bar,
           spring_stiffness: 20 kN/m}
  tank: {type: hydraulic.tank}
connections:
  - [supply.a, relief.inlet]
  - [relief.outlet, tank.a]
outputs: {lift: relief.x, flow: relief.flow}
simulation: {t_end: 0.5 s, output_interval: 10 ms, rtol: 1e-8}
)";
  const hpsim::Model model = hpsim::load_model_from_string(netlist, "relief_test.yaml");
  hpsim::System system(model);
  hpsim::MemoryRecorder recorder;
  hpsim::simulate(system, model.settings, recorder);
  return {recorder.rows.back()[0], recorder.rows.back()[1]};
}

TEST(ReliefValve, StaysShutBelowCracking) {
  const auto [lift, flow] = steady_state("95 bar");
  EXPECT_LE(lift, 0.0);
  EXPECT_EQ(flow, 0.0);
}

TEST(ReliefValve, OpensToTheSpringBalanceAboveCracking) {
  const auto [lift, flow] = steady_state("115 bar");
  const double seat_area = std::numbers::pi / 4.0 * 36e-6;
  const double dp = 115e5 - 101325.0;
  const double expected_lift = (dp - 100e5) * seat_area / 20e3;
  EXPECT_NEAR(lift, expected_lift, 1e-3 * expected_lift);
  const double expected_flow =
      0.7 * std::numbers::pi * 6e-3 * expected_lift * std::sqrt(2.0 * dp / 850.0);
  EXPECT_NEAR(flow, expected_flow, 0.01 * expected_flow);  // fluid density varies ~1 %
}

}  // namespace
