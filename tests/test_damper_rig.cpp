// The five damper variants on the rig: they run, their loops close, the proposed damper's
// F-V loop is narrower than the dual-accumulator damper's, and fluid is conserved.
#include <gtest/gtest.h>

#include "framework/damper_loop.hpp"
#include "framework/netlist.hpp"
#include "framework/recorder.hpp"
#include "framework/system.hpp"
#include "solvers/simulator.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

struct RigRun : testing::SimulationRun {
  DamperLoopMetrics loop() const {
    return analyze_damper_loop(recorder.times, column("displacement"), column("velocity"),
                               column("force"), 1.0 / 3.0, 0.34);
  }
};

RigRun run_rig(const std::string& variant, const LoadOptions& options = {}) {
  return {testing::simulate_file("models/damper_rig/" + variant + ".yaml", options)};
}

TEST(DamperRig, EveryVariantRunsAndItsLoopEnergyIsConsistent) {
  for (const char* variant : {"hydraulic", "compression_accumulator", "rebound_accumulator",
                              "hydro_pneumatic", "proposed_hpd"}) {
    const RigRun run = run_rig(variant);
    const DamperLoopMetrics loop = run.loop();
    ASSERT_TRUE(loop.force_mode3 && loop.force_mode4 && loop.force_mode1 && loop.force_mode2)
        << variant;
    // A damper dissipates: positive energy per cycle, and the F-D loop area is the same
    // integral taken over displacement.
    EXPECT_GT(loop.energy_per_cycle, 100.0) << variant;
    EXPECT_NEAR(loop.fd_loop_area, loop.energy_per_cycle, 1e-3 * loop.energy_per_cycle) << variant;
    EXPECT_NEAR(loop.max_velocity, 2.0 * M_PI * 3.0 * 0.025, 1e-3) << variant;
  }
}

TEST(DamperRig, ProposedLoopIsNarrowerThanTheDualAccumulatorsAtModerateVelocity) {
  const DamperLoopMetrics proposed = run_rig("proposed_hpd").loop();
  const DamperLoopMetrics dual = run_rig("hydro_pneumatic").loop();
  EXPECT_LT(*proposed.rebound_hysteresis, 0.5 * *dual.rebound_hysteresis);
  EXPECT_LT(*proposed.compression_hysteresis, *dual.compression_hysteresis);
}

TEST(DamperRig, ProposedDamperConservesFluidInItsClosedCircuit) {
  const RigRun run = run_rig("proposed_hpd");
  // The net flow into the upper accumulator through check valves 1 and 2, integrated,
  // equals the liquid it gained, read from its gas pressure by the polytropic law (the
  // 1 cm^3 of port liquid is compressible too: hence the 2 % tolerance).
  const auto q_in_upper = run.column("q_cv1");
  const auto q_out_upper = run.column("q_cv2");
  const auto p_gas = run.column("p_gas_rebound");
  double net_volume = 0.0;
  for (std::size_t i = 1; i < q_in_upper.size(); ++i) {
    const double dt = run.recorder.times[i] - run.recorder.times[i - 1];
    net_volume +=
        0.5 * dt * ((q_in_upper[i] - q_out_upper[i]) + (q_in_upper[i - 1] - q_out_upper[i - 1]));
  }
  // Gas volume from the polytropic law at the recorded gas pressure.
  const double v0 = 0.2e-3, p_pre = 5.3e6, gamma = 1.4;
  auto gas_volume = [&](double p) {
    return p > p_pre ? v0 * std::pow(p_pre / p, 1.0 / gamma) : v0;
  };
  const double liquid_change = gas_volume(p_gas.front()) - gas_volume(p_gas.back());
  EXPECT_GT(std::fabs(net_volume), 1e-7);  // the valves did pass fluid
  EXPECT_NEAR(net_volume, liquid_change, 0.02 * std::fabs(liquid_change) + 2e-9);
}

}  // namespace
}  // namespace hpsim
