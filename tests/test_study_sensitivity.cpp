// Sensitivity studies (`kind: sensitivity`): each parameter changed alone around a
// baseline. The free vibration of a mass on a spring and a damper has closed-form
// integrals of x^2 and v^2, so every value of the summary is known; the study file's
// mistakes are refused at file:line:column.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "framework/core/model.hpp"
#include "study/study.hpp"
#include "tests/load_errors.hpp"
#include "tests/temporary_folder.hpp"

namespace hpsim {
namespace {

namespace fs = std::filesystem;

// Study texts are read as if from models/studies/, so that the models exist.
const std::string kStudyPath = std::string(HPSIM_SOURCE_DIR) + "/models/studies/test.yaml";

const std::string kHead = "kind: sensitivity\nmodel: ../basics/mass_spring_damper.yaml\n";
const std::string kMetrics = "metrics: [{output: x}]\n";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The ModelError that loading `text` gives; fails the test when it loads.
ModelError load_error(const std::string& text) {
  return testing::study_load_error(text, kStudyPath);
}

// The free vibration of models/basics/mass_spring_damper.yaml from x0 = 10 mm at rest,
// with c = 2 N s/m (zeta = 0.1: the motion has died out, to e^-20, by 10 s).
// m x'' + c x' + k x = 0 gives, from the energy balance and from d(x v)/dt:
//   int_0^inf v^2 dt = k x0^2 / (2 c),  int_0^inf x^2 dt = x0^2 (m / (2 c) + c / (2 k)).
// The RMS of N + 1 samples dt apart over [0, T] is the trapezoidal sum's:
//   sqrt((int + dt x(0)^2 / 2) / (T + dt)), to O(dt^2).
constexpr double kX0 = 0.01, kT = 10.0, kDt = 1e-3;

double rms_x(double m, double k, double c) {
  const double integral = kX0 * kX0 * (m / (2 * c) + c / (2 * k));
  return std::sqrt((integral + kDt * kX0 * kX0 / 2) / (kT + kDt));
}

double rms_v(double k, double c) { return std::sqrt(k * kX0 * kX0 / (2 * c) / (kT + kDt)); }

const std::string kMassSpringDamper =
    "study: free_vibration\n"
    "kind: sensitivity\n"
    "model: ../basics/mass_spring_damper.yaml\n"
    "set: {c: 2 N*s/m}\n"
    "parameters:\n"
    "  k: 10 %\n"
    "  c: {low: 1.5 N*s/m, high: 3 N*s/m}\n"
    "  mass: {set: [body.mass], change: 20 %}\n"
    "metrics:\n"
    "  - {name: x_rms, output: x, statistic: rms}\n"
    "  - {name: v_rms, output: v, statistic: rms}\n"
    "settings: {t_end: 10 s}\n";

using Row = std::map<std::string, std::string>;

std::vector<Row> read_rows(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  auto split = [](const std::string& text) {
    std::vector<std::string> fields;
    std::stringstream stream(text);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    return fields;
  };
  const std::vector<std::string> header = split(line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split(line);
    Row row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class SensitivityStudy : public testing::TemporaryFolderTest {
 protected:
  // Runs every case of `study` into the test's folder and writes its summary.
  void run(const Study& study) {
    for (const StudyCase& study_case : study.cases()) {
      const CaseResult result = run_case(study, study_case, folder_.string());
      ASSERT_TRUE(result.ok) << study_case.name << ": " << result.error;
    }
    ASSERT_EQ(write_summary(study, {folder_.string()}, folder_.string()), 0);
  }
};

TEST_F(SensitivityStudy, TheCasesAreTheBaselineThenEachParametersLowAndHighSide) {
  const Study study = load_study_from_string(kMassSpringDamper, kStudyPath);
  ASSERT_EQ(study.kind, StudyKind::kSensitivity);
  const std::vector<StudyCase> cases = study.cases();
  ASSERT_EQ(cases.size(), 7u);
  EXPECT_EQ(cases[0].name, "baseline");
  EXPECT_EQ(cases[0].overrides, (Overrides{{"c", "2 N*s/m"}}));
  // +-10 % of k's nominal 100 N/m, written in the unit the parameter file uses.
  EXPECT_EQ(cases[1].name, "k__low");
  EXPECT_EQ(cases[1].overrides, (Overrides{{"c", "2 N*s/m"}, {"k", "90 N/m"}}));
  EXPECT_EQ(cases[2].name, "k__high");
  EXPECT_EQ(cases[2].overrides, (Overrides{{"c", "2 N*s/m"}, {"k", "110 N/m"}}));
  EXPECT_EQ(cases[3].overrides, (Overrides{{"c", "2 N*s/m"}, {"c", "1.5 N*s/m"}}));
  // body.mass is `$m` in the netlist: +-20 % of its value, in the mass's unit.
  EXPECT_EQ(cases[5].name, "mass__low");
  EXPECT_EQ(cases[5].overrides, (Overrides{{"c", "2 N*s/m"}, {"body.mass", "0.8 kg"}}));
  EXPECT_EQ(cases[6].overrides, (Overrides{{"c", "2 N*s/m"}, {"body.mass", "1.2 kg"}}));
  ASSERT_EQ(study.perturbations.size(), 3u);
  EXPECT_EQ(study.perturbations[0].nominal_text, "100 N/m");
  EXPECT_EQ(study.perturbations[1].nominal_text, "2 N*s/m");  // the study's set: the baseline
  EXPECT_EQ(study.perturbations[2].nominal_text, "1 kg");
}

// A component parameter the netlist does not give is changed around its default: the
// fluid's density for the orifice, 1000 Pa for its transition pressure.
TEST_F(SensitivityStudy, DefaultsOfComponentParametersAreTheirNominalValues) {
  const Study study = load_study_from_string(
      "kind: sensitivity\nmodel: ../basics/orifice_fill.yaml\n"
      "parameters: {orifice.density: 10 %, orifice.transition_pressure: 50 %}\n"
      "metrics: [{output: p}]\n",
      kStudyPath);
  ASSERT_EQ(study.perturbations.size(), 2u);
  EXPECT_EQ(study.perturbations[0].nominal_text, "850 kg/m^3");  // in the declared unit
  EXPECT_EQ(study.perturbations[0].low, (Overrides{{"orifice.density", "765 kg/m^3"}}));
  EXPECT_EQ(study.perturbations[1].nominal_text, "1000 Pa");
  EXPECT_EQ(study.perturbations[1].high, (Overrides{{"orifice.transition_pressure", "1500 Pa"}}));
  const ModelError zero =
      load_error(kHead + "parameters: {spring.preload: 10 %}\nmetrics: [{output: x}]\n");
  EXPECT_TRUE(contains(zero.what(), "zero-width perturbation: its nominal value is 0 N"))
      << zero.what();
}

// Every value of the summary against the closed form, the changes from the baseline, and
// each metric's rows sorted by swing: c, m, k for the RMS displacement (m / 2c dominates),
// c, k, m for the RMS velocity, which does not depend on m at all.
TEST_F(SensitivityStudy, TheSummaryHasTheClosedFormValuesSortedBySwing) {
  const Study study = load_study_from_string(kMassSpringDamper, kStudyPath);
  run(study);
  const std::vector<Row> rows = read_rows(folder_ / "summary.csv");
  ASSERT_EQ(rows.size(), 6u);
  struct Expected {
    std::string metric, parameter;
    double low, high;
  };
  const double x0 = rms_x(1, 100, 2), v0 = rms_v(100, 2);
  const std::vector<Expected> expected = {
      {"x_rms", "c", rms_x(1, 100, 1.5), rms_x(1, 100, 3)},
      {"x_rms", "mass", rms_x(0.8, 100, 2), rms_x(1.2, 100, 2)},
      {"x_rms", "k", rms_x(1, 90, 2), rms_x(1, 110, 2)},
      {"v_rms", "c", rms_v(100, 1.5), rms_v(100, 3)},
      {"v_rms", "k", rms_v(90, 2), rms_v(110, 2)},
      {"v_rms", "mass", v0, v0},
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const Expected& e = expected[i];
    SCOPED_TRACE(e.metric + " " + e.parameter);
    EXPECT_EQ(row.at("metric"), e.metric);
    EXPECT_EQ(row.at("parameter"), e.parameter);
    EXPECT_EQ(row.at("unit"), e.metric == "x_rms" ? "m" : "m/s");
    const double base = e.metric == "x_rms" ? x0 : v0;
    const double baseline = std::stod(row.at("baseline"));
    const double low = std::stod(row.at("value_low")), high = std::stod(row.at("value_high"));
    EXPECT_NEAR(baseline, base, 1e-5 * base);
    EXPECT_NEAR(low, e.low, 1e-5 * base);
    EXPECT_NEAR(high, e.high, 1e-5 * base);
    EXPECT_NEAR(std::stod(row.at("change_low")), low - baseline, 1e-9 * base);
    EXPECT_NEAR(std::stod(row.at("change_high")), high - baseline, 1e-9 * base);
    EXPECT_NEAR(std::stod(row.at("change_low_pct")), (e.low - base) / base * 100, 2e-3);
    EXPECT_NEAR(std::stod(row.at("change_high_pct")), (e.high - base) / base * 100, 2e-3);
    const double swing = std::max({base, e.low, e.high}) - std::min({base, e.low, e.high});
    EXPECT_NEAR(std::stod(row.at("swing")), swing, 1e-5 * base);
    EXPECT_NEAR(std::stod(row.at("swing_pct")), swing / base * 100, 2e-3);
  }
  EXPECT_EQ(rows[0].at("nominal"), "2 N*s/m");
  EXPECT_EQ(rows[0].at("low"), "1.5 N*s/m");
  EXPECT_EQ(rows[0].at("high"), "3 N*s/m");
  EXPECT_EQ(rows[2].at("low"), "90 N/m");
  // The mass changes the RMS velocity by the solver's error only.
  EXPECT_LT(std::fabs(std::stod(rows[5].at("swing_pct"))), 1e-4);

  // The Markdown has the same order, the values and the changes in % of the baseline.
  const std::string markdown = read_text(folder_ / "summary.md");
  const std::size_t x_table = markdown.find("## x_rms [m]");
  const std::size_t v_table = markdown.find("## v_rms [m/s]");
  ASSERT_NE(x_table, std::string::npos) << markdown;
  ASSERT_NE(v_table, std::string::npos) << markdown;
  const std::size_t c_row = markdown.find("| c | 1.5 N*s/m | 3 N*s/m |", x_table);
  const std::size_t mass_row = markdown.find("| mass | 0.8 kg | 1.2 kg |", x_table);
  const std::size_t k_row = markdown.find("| k | 90 N/m | 110 N/m |", x_table);
  EXPECT_LT(c_row, mass_row);
  EXPECT_LT(mass_row, k_row);
  EXPECT_LT(k_row, v_table);
  EXPECT_LT(markdown.find("| k | 90 N/m", v_table), markdown.find("| mass | 0.8 kg", v_table));
  // c = 1.5 N s/m raises the RMS velocity by sqrt(2 / 1.5) - 1.
  const std::size_t v_c_row = markdown.find("| c |", v_table);
  EXPECT_TRUE(contains(markdown.substr(v_c_row, markdown.find('\n', v_c_row) - v_c_row),
                       fmt::format("({:+.2f} %)", (std::sqrt(2 / 1.5) - 1) * 100)))
      << markdown;
  EXPECT_TRUE(contains(markdown, "| k | k | 100 N/m | 90 N/m (-10 %) | 110 N/m (+10 %) |"))
      << markdown;
  EXPECT_TRUE(contains(markdown, "| mass | body.mass | 1 kg | 0.8 kg (-20 %) | 1.2 kg (+20 %) |"))
      << markdown;
}

// A central difference of the study's k side against d(RMS v)/dk = RMS v / (2 k).
TEST_F(SensitivityStudy, ASmallChangeGivesTheAnalyticDerivative) {
  const Study study = load_study_from_string(
      "kind: sensitivity\nmodel: ../basics/mass_spring_damper.yaml\nset: {c: 2 N*s/m}\n"
      "parameters: {k: 1 %}\nmetrics: [{name: v_rms, output: v}]\nsettings: {t_end: 10 s}\n",
      kStudyPath);
  run(study);
  const std::vector<Row> rows = read_rows(folder_ / "summary.csv");
  ASSERT_EQ(rows.size(), 1u);
  const double derivative =
      (std::stod(rows[0].at("value_high")) - std::stod(rows[0].at("value_low"))) / (2 * 1.0);
  EXPECT_NEAR(derivative, rms_v(100, 2) / (2 * 100), 1e-3 * rms_v(100, 2) / (2 * 100));
}

// Parameters changed together show each one's value (a CSV field quoted for its commas);
// one whose cases have not run has no swing and comes last, its values n/a.
TEST_F(SensitivityStudy, AParameterWithoutResultsComesLastAndGroupsAreQuoted) {
  const Study study = load_study_from_string(
      "kind: sensitivity\nmodel: ../basics/mass_spring_damper.yaml\n"
      "parameters:\n  both: {set: [k, c], change: 10 %}\n  k: 10 %\n"
      "metrics: [{name: x_rms, output: x}]\nsettings: {t_end: 1 s}\n",
      kStudyPath);
  for (const StudyCase& study_case : study.cases()) {
    if (study_case.name.rfind("both", 0) == 0) continue;
    ASSERT_TRUE(run_case(study, study_case, folder_.string()).ok) << study_case.name;
  }
  EXPECT_EQ(write_summary(study, {folder_.string()}, folder_.string()), 2);
  std::stringstream csv(read_text(folder_ / "summary.csv"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1].rfind("x_rms,m,k,100 N/m,90 N/m,110 N/m,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("x_rms,m,both,\"100 N/m, 0.4 N*s/m\",\"90 N/m, 0.36 N*s/m\","
                           "\"110 N/m, 0.44 N*s/m\",",
                           0),
            0u)
      << lines[2];
  EXPECT_TRUE(lines[2].ends_with(",n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a")) << lines[2];
  const std::string markdown = read_text(folder_ / "summary.md");
  EXPECT_TRUE(contains(markdown, "- both__low: not run\n- both__high: not run\n")) << markdown;
}

// A parameter the model does not use changes nothing: the summary says so.
TEST_F(SensitivityStudy, AParameterThatChangesNothingIsNamed) {
  std::ifstream in(std::string(HPSIM_SOURCE_DIR) + "/models/basics/mass_spring_damper.yaml");
  std::stringstream netlist;
  netlist << in.rdbuf();
  std::string text = netlist.str();
  text.replace(text.find("parameters:\n"), 12, "parameters:\n  unused: 5 N\n");
  std::ofstream(folder_ / "model.yaml") << text;
  const Study study = load_study_from_string(
      fmt::format("kind: sensitivity\nmodel: {}\nparameters: {{unused: 10 %, k: 10 %}}\n"
                  "metrics: [{{output: x}}]\nsettings: {{t_end: 0.5 s}}\n",
                  (folder_ / "model.yaml").string()),
      kStudyPath);
  run(study);
  const std::string markdown = read_text(folder_ / "summary.md");
  const std::size_t section = markdown.find("## Parameters that changed nothing");
  ASSERT_NE(section, std::string::npos) << markdown;
  EXPECT_TRUE(contains(markdown.substr(section), "- unused\n")) << markdown;
  EXPECT_FALSE(contains(markdown.substr(section), "- k\n")) << markdown;
}

struct Refused {
  std::string what, text, message;
  int line, column;
};

TEST(SensitivityStudyErrors, EveryMistakeIsLocatedAndNamed) {
  const std::vector<Refused> refused = {
      {"unknown model parameter", kHead + "parameters:\n  kk: 10 %\n" + kMetrics,
       "unknown parameter 'kk' in", 4, 3},
      {"the loader's own words for it", kHead + "parameters:\n  kk: 10 %\n" + kMetrics,
       "the model has no parameter 'kk' (did you mean 'k'?)", 4, 3},
      {"unknown component parameter",
       kHead + "parameters:\n  x: {set: [spring.stifness], change: 10 %}\n" + kMetrics,
       "component 'spring' (translational.spring) has no parameter 'stifness'", 4, 13},
      {"unknown component", kHead + "parameters:\n  sprung.stiffness: 10 %\n" + kMetrics,
       "the model has no component 'sprung'", 4, 3},
      {"no numeric nominal value",
       "kind: sensitivity\nmodel: ../quarter_car/linear.yaml\nparameters:\n  road.kind: 10 %\n" +
           std::string("metrics: [{output: sprung_acc}]\n"),
       "a change of 10 % needs a numeric nominal value, and the model gives it 'random_steps'", 4,
       14},
      {"zero nominal value",
       "kind: sensitivity\nmodel: ../quarter_car/linear.yaml\nparameters:\n"
       "  road.delay: 5 %\nmetrics: [{output: sprung_acc}]\n",
       "zero-width perturbation: its nominal value is 0 s", 4, 15},
      {"zero change", kHead + "parameters: {k: 0 %}\n" + kMetrics,
       "parameter 'k': zero-width perturbation: a change of '0 %'", 3, 17},
      {"equal low and high", kHead + "parameters:\n  k: {low: 90 N/m, high: 90 N/m}\n" + kMetrics,
       "zero-width perturbation: low '90 N/m' and high '90 N/m'", 4, 26},
      {"equal values written differently",
       kHead + "parameters:\n  k: {low: 0.09 kN/m, high: 90 N/m}\n" + kMetrics,
       "zero-width perturbation", 4, 29},
      {"not a percentage", kHead + "parameters: {k: 0.1}\n" + kMetrics,
       "the change '0.1' is not a percentage", 3, 17},
      {"negative change", kHead + "parameters: {k: -10 %}\n" + kMetrics, "must be positive", 3, 17},
      {"change past 100 %", kHead + "parameters: {k: 100 %}\n" + kMetrics,
       "takes the low side to zero or through it", 3, 17},
      {"wrong dimension", kHead + "parameters:\n  k: {low: 90 kg, high: 110 N/m}\n" + kMetrics,
       "'90 kg' for 'k' has dimension kg, and its nominal value 100 N/m has kg*s^-2", 4, 12},
      {"no unit", kHead + "parameters:\n  k: {low: 90, high: 110 N/m}\n" + kMetrics,
       "'90' for 'k' has no unit", 4, 12},
      {"not a value", kHead + "parameters:\n  k: {low: 90 N/m, high: $k}\n" + kMetrics,
       "'$k' for 'k' is not a value", 4, 26},
      {"low without high", kHead + "parameters:\n  k: {low: 90 N/m}\n" + kMetrics,
       "parameter 'k': 'high:' is missing", 4, 6},
      {"change and low", kHead + "parameters:\n  k: {change: 10 %, low: 90 N/m}\n" + kMetrics,
       "give either 'change:' or 'low:' and 'high:', not both", 4, 26},
      {"unknown entry key", kHead + "parameters:\n  k: {change: 10 %, by: 2}\n" + kMetrics,
       "unknown key 'by'", 4, 21},
      {"a name twice in set", kHead + "parameters:\n  s: {set: [k, k], change: 10 %}\n" + kMetrics,
       "'set:' names 'k' twice", 4, 16},
      {"a name that is a path", kHead + "parameters:\n  ../k: 10 %\n" + kMetrics,
       "a parameter name '../k' must be a single folder name", 4, 3},
      {"unknown output", kHead + "parameters: {k: 10 %}\nmetrics: [{output: y}]\n",
       "metric 'y_rms': the model records no output 'y' (outputs: x, v, a, spring_force)", 4, 20},
      {"metrics after the end",
       kHead + "parameters: {k: 10 %}\n" + kMetrics + "settings: {t_end: 1 s, metrics_from: 2 s}\n",
       "metrics_from 2 s is later than the end of the run (t_end = 1 s)", 5, 38},
      {"no parameters", kHead + kMetrics, "'parameters:' must be a map", 1, 1},
      {"no model", "kind: sensitivity\nparameters: {k: 10 %}\n" + kMetrics,
       "a sensitivity study needs 'model:'", 1, 1},
      {"a missing model file",
       "kind: sensitivity\nmodel: ../basics/none.yaml\nparameters: {k: 10 %}\n" + kMetrics,
       "model file", 2, 8},
      {"a baseline that does not load",
       kHead + "set: {k: 5 kg}\nparameters: {c: 10 %}\n" + kMetrics,
       "the model does not load with the study's 'set:'", 2, 8},
      {"variants in a sensitivity study",
       kHead + "variants: []\nparameters: {k: 10 %}\n" + kMetrics,
       "'variants:' belongs to a comparison study", 3, 1},
      {"repeats in a sensitivity study",
       kHead + "repeats: {seed: [1, 2]}\nparameters: {k: 10 %}\n" + kMetrics,
       "'repeats:' belongs to a comparison study", 3, 1},
      {"parameters in a comparison",
       "variants:\n  - {name: a, model: ../basics/mass_spring_damper.yaml}\n"
       "parameters: {k: 10 %}\n" +
           kMetrics,
       "'parameters:' belongs to a sensitivity study: add 'kind: sensitivity'", 3, 1},
      {"unknown kind", "kind: tornado\n" + kMetrics, "unknown study kind 'tornado'", 1, 7},
  };
  for (const Refused& r : refused) {
    SCOPED_TRACE(r.what);
    const ModelError error = load_error(r.text);
    EXPECT_TRUE(contains(error.what(), r.message)) << error.what();
    EXPECT_EQ(error.where().file, kStudyPath);
    EXPECT_EQ(error.where().line, r.line) << error.what();
    EXPECT_EQ(error.where().column, r.column) << error.what();
  }
}

}  // namespace
}  // namespace hpsim
