// The roll-plane interconnected trucks (paper Sec. 4.3, Case 2): fluid mass in a closed
// interconnected circuit, closed links against the standalone truck, which motions drive
// flow through a link, and the study's models on the calibrated input against the trends
// of the paper's Table 3.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>

#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

const std::string kDirectory = std::string(HPSIM_SOURCE_DIR) + "/models/interconnected/";

// A Case 2 truck with the given damper and link, the wheels' phases (radians, corners
// 1..8) and extra outputs, simulated for `seconds`.
testing::SimulationRun truck_on_sines(
    const std::string& damper, const std::string& link, const std::vector<double>& phases,
    const std::string& outputs, double seconds,
    const std::vector<std::pair<std::string, std::string>>& overrides = {},
    const std::string& rtol = "1e-7") {
  std::string phase_values;
  for (std::size_t k = 0; k < phases.size(); ++k)
    phase_values += ", phase_" + std::to_string(k + 1) + ": " + std::to_string(phases[k]) + " rad";
  const std::string text = R"(
include_parameters: ../truck/parameters.yaml
components:
  truck: {subsystem: ../truck/truck.yaml, damper: )" +
                           damper + ", interconnection: " + link +
                           R"(, k_ar: 0 N*m/rad, road_kind: sine,
          road_delays: 0, road_amplitude: 0.02 m, road_frequency: 1.5 Hz)" +
                           phase_values + R"(}
outputs:
  body_az: truck.body_az
  roll_acc: truck.roll_acc
)" + outputs +
                           "simulation: {t_end: " + std::to_string(seconds) +
                           " s, output_interval: 5 ms, rtol: " + rtol + ", atol: " + rtol +
                           ", start: settle}\n";
  LoadOptions options;
  options.overrides = overrides;
  return testing::simulate_model(load_model_from_string(text, kDirectory + "test.yaml", options));
}

double rms(const std::vector<double>& values, std::size_t from = 0) {
  double sum = 0.0;
  for (std::size_t i = from; i < values.size(); ++i) sum += values[i] * values[i];
  return std::sqrt(sum / static_cast<double>(values.size() - from));
}

const std::vector<double> kCase2Phases = {0, M_PI / 2, M_PI / 2, 0, 0, M_PI / 2, M_PI / 2, 0};

TEST(Interconnected, FluidMassOfEachClosedCircuitIsConserved) {
  // Axle 1 of each interconnected truck, with hoses for the proposed HPIS: the two
  // dampers (chambers, and accumulators where they have them) and the links form one
  // closed circuit; no fluid enters or leaves it.
  struct Circuit {
    std::string damper, link;
    std::vector<std::string> stores;  // components holding fluid, in each damper / link
  };
  const std::vector<Circuit> circuits = {
      {"hydraulic", "link_orifices", {"damper"}},
      {"hydro_pneumatic", "link_orifices", {"damper", "accumulator_upper", "accumulator_lower"}},
      {"proposed_hpd", "link_hoses", {"damper", "accumulator_upper", "accumulator_lower"}}};
  for (const Circuit& circuit : circuits) {
    std::string outputs;
    std::vector<std::string> names;
    for (int k = 1; k <= 2; ++k) {
      for (const std::string& store : circuit.stores) {
        names.push_back("m_" + store + "_" + std::to_string(k));
        outputs += "  " + names.back() + ": truck.corner" + std::to_string(k) + ".damper." + store +
                   ".mass\n";
      }
    }
    if (circuit.link == "link_hoses") {
      outputs += "  m_hose1: truck.link1.mass_hose1\n  m_hose2: truck.link1.mass_hose2\n";
      names.insert(names.end(), {"m_hose1", "m_hose2"});
    }
    outputs += "  q_in1: truck.link1.q_in1\n";
    const auto run =
        truck_on_sines(circuit.damper, circuit.link, kCase2Phases, outputs, 2.0, {}, "1e-10");
    std::vector<double> total(run.column(names[0]).size(), 0.0);
    for (const std::string& name : names) {
      const auto column = run.column(name);
      for (std::size_t i = 0; i < total.size(); ++i) total[i] += column[i];
    }
    const auto [low, high] = std::minmax_element(total.begin(), total.end());
    // The states are pressures, so the discrete solution keeps the mass to the solver's
    // tolerances: 1e-8 relative claimed at rtol = atol = 1e-10 (measured up to 1.2e-9).
    EXPECT_LT((*high - *low) / total[0], 1e-8) << circuit.damper << ": " << total[0] << " kg";
    EXPECT_GT(rms(run.column("q_in1")), 1e-5) << circuit.damper;  // fluid does cross
  }
}

TEST(Interconnected, ClosedLinksGiveTheStandaloneResponse) {
  // Links with a 1 um orifice pass no fluid to speak of: the proposed HPIS is then the
  // standalone truck.
  std::vector<std::pair<std::string, std::string>> closed;
  for (int axle = 1; axle <= 4; ++axle) {
    closed.emplace_back("truck.link" + std::to_string(axle) + ".interconnect_diameter", "1 um");
  }
  const auto linked =
      truck_on_sines("proposed_hpd", "link_orifices", kCase2Phases, "", 3.0, closed);
  const auto standalone = truck_on_sines("proposed_hpd", "link_none", kCase2Phases, "", 3.0);
  const auto a = linked.column("body_az"), b = standalone.column("body_az");
  ASSERT_EQ(a.size(), b.size());
  double largest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) largest = std::max(largest, std::fabs(a[i] - b[i]));
  EXPECT_LT(largest, 1e-3 * rms(b)) << "RMS " << rms(b);
}

TEST(Interconnected, BounceDrivesFlowAcrossTheLinksAndRollLittle) {
  // Each link joins one damper's rebound chamber to the other's compression chamber. In
  // bounce (both wheels alike) one end is compressed while the other expands: fluid
  // crosses. In roll (the sides in antiphase) both ends are compressed together: little
  // crosses.
  const std::string outputs = "  q_in1: truck.link1.q_in1\n  q_in2: truck.link1.q_in2\n";
  const std::vector<double> bounce(8, 0.0);
  const std::vector<double> roll = {0, M_PI, 0, M_PI, 0, M_PI, 0, M_PI};
  const auto in_bounce = truck_on_sines("hydro_pneumatic", "link_orifices", bounce, outputs, 4.0);
  const auto in_roll = truck_on_sines("hydro_pneumatic", "link_orifices", roll, outputs, 4.0);
  const std::size_t settled = 200;  // after 1 s
  const double bounce_flow = rms(in_bounce.column("q_in1"), settled);
  const double roll_flow = rms(in_roll.column("q_in1"), settled);
  EXPECT_GT(bounce_flow, 5.0 * roll_flow) << bounce_flow << " vs " << roll_flow;
  std::cout << "link 1 RMS flow: bounce " << bounce_flow << ", roll " << roll_flow << " m^3/s\n";
}

TEST(Interconnected, CalibratedCase2GivesThePapersTrends) {
  // The four models of models/studies/table3_interconnected.yaml as they are, RMS from
  // 2 s as in the study. Their sine is calibrated so that the standalone truck has the
  // paper's RMS vertical acceleration (3.37 m/s^2, calibrate_sine.py). Paper Table 3: the
  // proposed HPIS has the lowest vertical acceleration of the interconnected trucks and
  // the HIS the highest (3.02 / 3.30 / 3.73), and the proposed HPIS a lower roll than the
  // HIS (0.27 / 0.40). Its roll below the HPIS's and its pitch at the standalone truck's,
  // which the paper also has, need smaller links (next test); the 3 mm links keep the
  // vertical ordering instead (docs/reproduction.md, Table 3).
  const std::size_t from = 400;  // 2 s at 5 ms
  struct Rms {
    double vertical, roll, pitch;
  };
  const auto case2 = [&](const std::string& name) {
    const auto run = testing::simulate_file("models/interconnected/" + name + ".yaml");
    return Rms{rms(run.column("body_az"), from), rms(run.column("roll_acc"), from),
               rms(run.column("pitch_acc"), from)};
  };
  const Rms standalone = case2("standalone"), his = case2("his"), hpis = case2("hpis"),
            proposed = case2("proposed_hpis");
  EXPECT_NEAR(standalone.vertical, 3.37, 0.03 * 3.37)
      << "the sine no longer gives the calibrated response: rerun "
         "models/interconnected/calibrate_sine.py and update the models' sine_amplitude";
  EXPECT_LT(proposed.vertical, hpis.vertical);
  EXPECT_LT(hpis.vertical, his.vertical);
  EXPECT_GT(his.vertical, standalone.vertical);
  EXPECT_LT(proposed.roll, his.roll);
  EXPECT_LT(proposed.pitch, his.pitch);
}

TEST(Interconnected, SmallerLinksGiveTheProposedHpisThePapersRollAndPitch) {
  // models/studies/table3_link_diameter.yaml: with 2 mm links (3 mm in the models) the
  // proposed HPIS has a lower roll than the HPIS, as in the paper, and no pitch penalty
  // (within 1.2 times the standalone truck's), at the price of the HIS's vertical rank.
  const std::size_t from = 400;  // 2 s at 5 ms
  LoadOptions links;
  for (int axle = 1; axle <= 4; ++axle) {
    links.overrides.emplace_back(fmt::format("truck.link{}.interconnect_diameter", axle), "2 mm");
  }
  const auto standalone = testing::simulate_file("models/interconnected/standalone.yaml");
  const auto hpis = testing::simulate_file("models/interconnected/hpis.yaml", links);
  const auto proposed = testing::simulate_file("models/interconnected/proposed_hpis.yaml", links);
  EXPECT_LT(rms(proposed.column("roll_acc"), from), rms(hpis.column("roll_acc"), from));
  EXPECT_LT(rms(proposed.column("pitch_acc"), from),
            1.2 * rms(standalone.column("pitch_acc"), from));
}

}  // namespace
}  // namespace hpsim
