// Outputs in the units people read: {of: component.item, unit: U} records the item in U,
// dimension-checked, with U in the units file; sensors and trims still see SI.
#include <gtest/gtest.h>

#include <string>

#include "framework/netlist/netlist.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

const std::string kFill =
    "model: units\n"
    "components:\n"
    "  supply: {type: hydraulic.pressure_source, pressure: 100 bar}\n"
    "  orifice: {type: hydraulic.turbulent_orifice, diameter: 0.5 mm, cq: 0.7}\n"
    "  chamber: {type: hydraulic.volume, volume: 1 L, p0: 1 bar}\n"
    "connections: [[supply.a, orifice.a], [orifice.b, chamber.a]]\n"
    "simulation: {t_end: 0.05 s, output_interval: 10 ms}\n"
    "outputs:\n"
    "  p: chamber.a\n"
    "  flow: orifice.flow\n";

TEST(OutputUnits, AnOutputIsRecordedInTheUnitAskedFor) {
  const testing::SimulationRun run = testing::simulate_text(
      kFill + "  p_bar: {of: chamber.a, unit: bar}\n  flow_lpm: {of: orifice.flow, unit: L/min}\n");
  EXPECT_EQ(run.model.outputs[2].unit, "bar");
  EXPECT_EQ(run.model.outputs[3].unit, "L/min");
  const auto p = run.column("p"), p_bar = run.column("p_bar");
  const auto flow = run.column("flow"), flow_lpm = run.column("flow_lpm");
  ASSERT_GT(p.size(), 3u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_DOUBLE_EQ(p_bar[i], p[i] / 1e5);
    EXPECT_NEAR(flow_lpm[i], flow[i] * 60000.0, 1e-12 * std::abs(flow[i] * 60000.0));
  }
}

TEST(OutputUnits, AUnitOfAnotherDimensionIsALocatedError) {
  try {
    load_model_from_string(kFill + "  q: {of: orifice.flow, unit: bar}\n", "units.yaml");
    FAIL() << "a pressure unit on a flow loaded";
  } catch (const ModelError& error) {
    EXPECT_EQ(error.where().line, 11);
    EXPECT_EQ(error.where().column, 31);
    EXPECT_NE(std::string(error.what())
                  .find("output 'q': unit 'bar' has dimension Pa, but orifice.flow is in m^3/s"),
              std::string::npos)
        << error.what();
  }
  try {
    load_model_from_string(kFill + "  q: {of: orifice.flow, units: L/min}\n", "units.yaml");
    FAIL() << "a misspelt key loaded";
  } catch (const ModelError& error) {
    EXPECT_NE(std::string(error.what()).find("unknown key 'units'"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace hpsim
