// A case's metrics are computed while its run records its outputs, without keeping the
// run: they equal the statistics of the whole run read back from the case's result.csv
// (written with every digit, so its doubles are the run's), for every kind of statistic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "framework/analysis/comfort.hpp"
#include "framework/analysis/damper_loop.hpp"
#include "framework/io/csv_table.hpp"
#include "study/study.hpp"
#include "tests/temporary_folder.hpp"

namespace hpsim {
namespace {

// Study texts are read as if from models/studies/, so that the variants' models exist.
const std::string kStudyPath = std::string(HPSIM_SOURCE_DIR) + "/models/studies/test.yaml";

class StudyMetrics : public testing::TemporaryFolderTest {
 protected:
  // The values of the study's only case, run into the test's folder; and its result.csv.
  std::vector<double> run(const std::string& text) {
    const Study study = load_study_from_string(text, kStudyPath);
    const CaseResult result = run_case(study, study.cases().at(0), folder_.string());
    EXPECT_TRUE(result.ok) << result.error;
    table_ = read_csv(case_folder(folder_.string(), study.cases().at(0)) + "/result.csv");
    return result.values;
  }
  // The samples of `output` at t >= from.
  std::vector<double> window(const std::string& output, double from) const {
    const std::vector<double>& times = table_.column("time");
    const std::vector<double>& values = table_.column(output);
    std::vector<double> kept;
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (times[i] >= from) kept.push_back(values[i]);
    }
    return kept;
  }

  CsvTable table_;
};

double root_mean_square(const std::vector<double>& values) {
  double squares = 0.0;
  for (double value : values) squares += value * value;
  return std::sqrt(squares / static_cast<double>(values.size()));
}

TEST_F(StudyMetrics, AbsoluteMaximumCrestFactorAndPercentilesOfTheWindow) {
  const std::vector<double> values =
      run("variants: [{name: free, model: ../basics/mass_spring_damper.yaml}]\n"
          "metrics:\n"
          "  - {output: x, statistic: absmax}\n"
          "  - {output: x, statistic: crest_factor}\n"
          "  - {output: x, statistic: p50}\n"
          "  - {output: x, statistic: p95}\n"
          "  - {output: v, statistic: p99}\n"
          "settings: {metrics_from: 0.5 s}\n");
  ASSERT_EQ(values.size(), 5u);
  std::vector<double> x = window("x", 0.5), v = window("v", 0.5);
  double absolute_maximum = 0.0;
  for (double value : x) absolute_maximum = std::max(absolute_maximum, std::abs(value));
  EXPECT_EQ(values[0], absolute_maximum);
  EXPECT_DOUBLE_EQ(values[1], absolute_maximum / root_mean_square(x));
  // numpy's default percentile: linear between the ranks around q/100 (n - 1).
  const auto percentile = [](std::vector<double> samples, double q) {
    std::sort(samples.begin(), samples.end());
    const double position = q / 100.0 * static_cast<double>(samples.size() - 1);
    const auto below = static_cast<std::size_t>(position);
    const double fraction = position - static_cast<double>(below);
    return below + 1 < samples.size()
               ? samples[below] + fraction * (samples[below + 1] - samples[below])
               : samples[below];
  };
  EXPECT_EQ(values[2], percentile(x, 50));
  EXPECT_EQ(values[3], percentile(x, 95));
  EXPECT_EQ(values[4], percentile(v, 99));
  // A decaying oscillation about 0: its median is near 0, its 95th percentile below its peak.
  EXPECT_LT(values[3], absolute_maximum);
  EXPECT_GT(values[3], values[2]);
}

TEST_F(StudyMetrics, StatisticsOfTheWindowEqualThoseOfTheWholeRecordedRun) {
  const std::vector<double> values =
      run("variants: [{name: free, model: ../basics/mass_spring_damper.yaml}]\n"
          "metrics:\n"
          "  - {output: x, statistic: rms}\n"
          "  - {output: v, statistic: mean}\n"
          "  - {output: x, statistic: min}\n"
          "  - {output: x, statistic: max}\n"
          "  - {output: a, statistic: peak_to_peak}\n"
          "  - {output: a, statistic: wk_rms}\n"
          "  - {output: a, statistic: wk_vdv}\n"
          "  - {output: a, statistic: wd_rms}\n"
          "settings: {t_end: 2 s, metrics_from: 0.5 s}\n");
  ASSERT_EQ(values.size(), 8u);
  const std::vector<double> x = window("x", 0.5), v = window("v", 0.5), a = window("a", 0.5);
  ASSERT_EQ(x.size(), 1501u);
  double v_sum = 0.0;
  for (double value : v) v_sum += value;
  const double dt = 1e-3;
  EXPECT_DOUBLE_EQ(values[0], root_mean_square(x));
  EXPECT_DOUBLE_EQ(values[1], v_sum / static_cast<double>(v.size()));
  EXPECT_EQ(values[2], *std::min_element(x.begin(), x.end()));
  EXPECT_EQ(values[3], *std::max_element(x.begin(), x.end()));
  EXPECT_EQ(values[4],
            *std::max_element(a.begin(), a.end()) - *std::min_element(a.begin(), a.end()));
  EXPECT_NEAR(values[5], root_mean_square(apply_weighting(Weighting::kWk, a, dt)),
              1e-9 * values[5]);
  EXPECT_NEAR(values[6], vibration_dose_value(apply_weighting(Weighting::kWk, a, dt), dt),
              1e-9 * values[6]);
  EXPECT_NEAR(values[7], root_mean_square(apply_weighting(Weighting::kWd, a, dt)),
              1e-9 * values[7]);
}

// The loop metrics read the run's last period, whatever the window; each is exactly what
// analyzing the whole run gives.
TEST_F(StudyMetrics, LoopMetricsOfTheLastPeriodEqualTheWholeRunsAnalysis) {
  const std::vector<double> values =
      run("variants: [{name: rig, model: ../damper_rig/proposed_hpd.yaml}]\n"
          "metrics:\n"
          "  - {output: force, statistic: loop_energy, period: (1/3) s}\n"
          "  - {output: force, statistic: loop_force_mode1, period: (1/3) s}\n"
          "  - {output: force, statistic: loop_force_mode2, period: (1/3) s}\n"
          "  - {output: force, statistic: loop_force_mode3, period: (1/3) s, velocity: 0.2 m/s}\n"
          "  - {output: force, statistic: loop_force_mode4, period: (1/3) s}\n"
          "  - {output: force, statistic: loop_hysteresis_rebound, period: (1/3) s}\n"
          "  - {output: force, statistic: loop_hysteresis_compression, period: 0.25 s}\n"
          "settings: {t_end: 1 s, metrics_from: 0.9 s}\n");
  ASSERT_EQ(values.size(), 7u);
  const auto loop = [&](double period, double velocity) {
    return analyze_damper_loop(table_.column("time"), table_.column("displacement"),
                               table_.column("velocity"), table_.column("force"), period, velocity);
  };
  const DamperLoopMetrics third = loop(1.0 / 3.0, 0.34);
  EXPECT_EQ(values[0], third.energy_per_cycle);
  EXPECT_EQ(values[1], third.force_mode1.value());
  EXPECT_EQ(values[2], third.force_mode2.value());
  EXPECT_EQ(values[3], loop(1.0 / 3.0, 0.2).force_mode3.value());
  EXPECT_EQ(values[4], third.force_mode4.value());
  EXPECT_EQ(values[5], third.rebound_hysteresis.value());
  EXPECT_EQ(values[6], loop(0.25, 0.34).compression_hysteresis.value());
}

}  // namespace
}  // namespace hpsim
