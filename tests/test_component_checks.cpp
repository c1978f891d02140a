// Parameter combinations a component must refuse because its law would give a wrong or
// undefined answer, each as a located error naming the parameter, and the boundary case it
// still accepts behaving physically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "framework/netlist/netlist.hpp"
#include "tests/load_errors.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

using testing::expect_load_error;

// Open, a check valve with hysteresis passes flow down to dp = cracking - hysteresis, so
// hysteresis above the cracking pressure (in particular any hysteresis with cracking 0)
// would let it pass flow from a to b against the pressure, and its orifice law take the
// square root of a negative dp.
TEST(ComponentChecks, CheckValveHysteresisMustNotExceedTheCrackingPressure) {
  expect_load_error(R"(components:
  v: {type: hydraulic.check_valve, cracking_pressure: 0 bar, hysteresis: 0.5 bar, gradient: 1 L/min/bar}
)",
                    "net.yaml:2:74",
                    {"component 'v'", "parameter 'hysteresis'", "cracking_pressure > 0"});
  expect_load_error(R"(components:
  v: {type: hydraulic.check_valve, cracking_pressure: 1 bar, hysteresis: 2 bar, gradient: 1 L/min/bar}
)",
                    "net.yaml:2:74",
                    {"parameter 'hysteresis'", "hysteresis (200000 Pa)",
                     "must not exceed cracking_pressure (100000 Pa)", "dp = -100000 Pa"});
  EXPECT_NO_THROW(load_model_from_string(R"(components:
  v: {type: hydraulic.check_valve, cracking_pressure: 0 bar, gradient: 1 L/min/bar}
)",
                                         "net.yaml"))
      << "no hysteresis: cracking 0 is an ideal diode";
}

TEST(ComponentChecks, CheckValveClosingAtZeroPressureDropNeverFlowsBackwards) {
  // hysteresis = cracking: opens at 1 bar, closes at dp = 0, the lowest closing point the
  // check allows. dp = 0.5 bar + 2.5 bar sin(2 pi t) swings to -2 bar: the orifice law
  // stays finite and passes flow only while dp > 0.
  const auto run = testing::simulate_text(R"(
components:
  wave: {type: signal.sine, amplitude: 2.5e5, frequency: 1 Hz, offset: 3.5e5}
  source: {type: hydraulic.pressure_source, pressure: 1 bar}
  valve: {type: hydraulic.check_valve, law: orifice, cracking_pressure: 1 bar, hysteresis: 1 bar,
          saturation_pressure: 3 bar, diameter: 2 mm}
  tank: {type: hydraulic.pressure_source, pressure: 3 bar}
connections:
  - [wave.y, source.p_set]
  - [source.a, valve.a]
  - [valve.b, tank.a]
outputs: {flow: valve.flow, dp: valve.dp}
simulation: {t_end: 2 s, output_interval: 1 ms, rtol: 1e-8}
)");
  const std::vector<double> flow = run.column("flow");
  const std::vector<double> dp = run.column("dp");
  int open_rows = 0;
  for (std::size_t i = 0; i < flow.size(); ++i) {
    ASSERT_TRUE(std::isfinite(flow[i])) << "t = " << run.recorder.times[i];
    EXPECT_GE(flow[i], 0.0) << "t = " << run.recorder.times[i];
    if (flow[i] > 0.0) {
      ++open_rows;
      EXPECT_GT(dp[i], 0.0) << "t = " << run.recorder.times[i];
    }
  }
  EXPECT_GT(open_rows, 200);
  EXPECT_LT(*std::min_element(dp.begin(), dp.end()), -1.5e5) << "the swing reaches dp < 0";
}

}  // namespace
}  // namespace hpsim
