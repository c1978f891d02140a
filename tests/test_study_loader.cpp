// Study files that would run something other than what they say are refused, located:
// repeated keys, sweeps too large to count in an int, names that are paths, values that
// share a case folder. Case results that were cut short are reported, not parsed, and the
// study's own loops stop when interrupted.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/core/interruption.hpp"
#include "framework/core/model.hpp"
#include "study/study.hpp"
#include "tests/load_errors.hpp"
#include "tests/temporary_folder.hpp"

namespace hpsim {
namespace {

namespace fs = std::filesystem;

// Study texts are read as if from models/studies/, so that the variants' models exist.
const std::string kStudyPath = std::string(HPSIM_SOURCE_DIR) + "/models/studies/test.yaml";
const std::string kVariant = "  - {name: a, model: ../basics/mass_spring_damper.yaml}\n";

// The ModelError that loading `text` gives; fails the test when it loads.
ModelError load_error(const std::string& text) {
  return testing::study_load_error(text, kStudyPath);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(StudyLoader, ARepeatedSweepKeyIsRefusedWithBothLocations) {
  const ModelError error = load_error("variants:\n" + kVariant +
                                      "sweep: {k: [100 N/m, 200 N/m], k: [300 N/m, 400 N/m]}\n"
                                      "metrics: [{output: x}]\n");
  EXPECT_EQ(error.where().line, 3);
  EXPECT_EQ(error.where().column, 32);
  EXPECT_TRUE(contains(error.what(),
                       "'sweep:': duplicate key 'k' (first defined at " + kStudyPath + ":3:9)"))
      << error.what();
}

TEST(StudyLoader, ARepeatedKeyIsRefusedInEveryMap) {
  const std::vector<std::pair<std::string, std::string>> studies = {
      {"top level", "variants:\n" + kVariant + "metrics: [{output: x}]\nmetrics: [{output: v}]\n"},
      {"variant",
       "variants:\n  - {name: a, name: b, model: ../basics/mass_spring_damper.yaml}\n"
       "metrics: [{output: x}]\n"},
      {"set",
       "variants:\n  - {name: a, model: ../basics/mass_spring_damper.yaml,\n"
       "     set: {m: 1 kg, m: 2 kg}}\nmetrics: [{output: x}]\n"},
      {"repeats",
       "variants:\n" + kVariant + "repeats: {seed: [1], seed: [2]}\n" + "metrics: [{output: x}]\n"},
      {"metric", "variants:\n" + kVariant + "metrics: [{output: x, output: v}]\n"},
      {"settings",
       "variants:\n" + kVariant + "metrics: [{output: x}]\nsettings: {t_end: 1 s, t_end: 2 s}\n"},
  };
  for (const auto& [where, text] : studies) {
    const ModelError error = load_error(text);
    EXPECT_TRUE(contains(error.what(), "duplicate key")) << where << ": " << error.what();
    EXPECT_GT(error.where().line, 0) << where;
  }
}

// A fuzz input: fifteen repeated sweep keys of ten values, 10^15 cases, once built until
// memory ran out. Refused at the second key, before anything is counted.
TEST(StudyLoader, FifteenRepeatedSweepKeysAreRefusedAtOnce) {
  std::string sweep = "sweep:\n";
  for (int i = 0; i < 15; ++i) sweep += "  spring.stiffness: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n";
  const auto start = std::chrono::steady_clock::now();
  const ModelError error =
      load_error("variants:\n" + kVariant + sweep + "metrics: [{output: x}]\n");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_EQ(error.where().line, 5);
  EXPECT_TRUE(contains(error.what(), "duplicate key 'spring.stiffness'")) << error.what();
}

std::string values(int count) {
  std::string list = "[";
  for (int i = 0; i < count; ++i) list += (i > 0 ? ", " : "") + std::to_string(i + 1);
  return list + "]";
}

// 256^4 points overflowed the int case count: "0 cases, 0 failed", exit status 0.
TEST(StudyLoader, ASweepTooLargeToRunIsRefusedWithItsCountAtTheSweep) {
  std::string sweep = "sweep:\n";
  for (const char* key : {"a", "b", "c", "d"}) sweep += fmt::format("  {}: {}\n", key, values(256));
  const ModelError error =
      load_error("variants:\n" + kVariant + sweep + "metrics: [{output: x}]\n");
  EXPECT_EQ(error.where().line, 4);  // the sweep's map starts on the line after 'sweep:'
  EXPECT_TRUE(contains(error.what(),
                       "4294967296 cases (1 variant x 4294967296 sweep points (256 x 256 x 256 "
                       "x 256)); at most 100000 can run"))
      << error.what();
}

TEST(StudyLoader, CasesPastTheLimitAreRefusedEvenWhenTheyFitAnInt) {
  std::string sweep = "sweep:\n";
  for (int key = 0; key < 17; ++key) sweep += fmt::format("  k{}: [1, 2]\n", key);
  const ModelError error = load_error(
      "variants:\n" + kVariant + "  - {name: b, model: ../basics/mass_spring_damper.yaml}\n" +
      sweep + "repeats: {seed: [1, 2, 3]}\nmetrics: [{output: x}]\n");
  EXPECT_TRUE(contains(error.what(), "786432 cases (2 variants x 131072 sweep points"))
      << error.what();
  EXPECT_TRUE(contains(error.what(), "x 3 repeats)")) << error.what();
}

TEST(StudyLoader, AStudyBuiltInCodePastTheLimitThrowsInsteadOfOverflowing) {
  Study study;
  study.variants = {{"a", "a.yaml", {}}};
  std::vector<std::string> many(256, "1");
  for (const char* key : {"a", "b", "c", "d"}) study.sweep.emplace_back(key, many);
  EXPECT_THROW(study.points(), std::length_error);
  EXPECT_THROW(study.cases(), std::length_error);
}

TEST(StudyLoader, NamesThatAreNotOneFolderAreRefusedAtTheName) {
  for (const std::string name : {"../../x", "/tmp/absolute", "a/b", ".", "..", "''"}) {
    const ModelError error =
        load_error("variants:\n  - {model: ../basics/mass_spring_damper.yaml,\n     name: " + name +
                   "}\nmetrics: [{output: x}]\n");
    EXPECT_EQ(error.where().line, 3) << name << ": " << error.what();
    EXPECT_EQ(error.where().column, 12) << name << ": " << error.what();
  }
  const ModelError path = load_error(
      "variants:\n  - {model: ../basics/mass_spring_damper.yaml, "
      "name: ../../x}\nmetrics: [{output: x}]\n");
  EXPECT_TRUE(contains(path.what(), "a variant name '../../x' must be a single folder name"))
      << path.what();
  const ModelError study =
      load_error("study: ../outside\nvariants:\n" + kVariant + "metrics: [{output: x}]\n");
  EXPECT_EQ(study.where().line, 1);
  EXPECT_TRUE(contains(study.what(), "the study name '../outside'")) << study.what();
}

TEST(StudyLoader, NamesThatWouldShiftTheSummaryColumnsAreRefused) {
  const ModelError variant = load_error(
      "variants:\n  - {name: 'a,b', model: ../basics/mass_spring_damper.yaml}\n"
      "metrics: [{output: x}]\n");
  EXPECT_TRUE(contains(variant.what(), "without ','")) << variant.what();
  const ModelError metric =
      load_error("variants:\n" + kVariant + "metrics: [{output: x, name: 'rms|x'}]\n");
  EXPECT_EQ(metric.where().line, 3);
  EXPECT_TRUE(contains(metric.what(), "a metric name 'rms|x'")) << metric.what();
}

TEST(StudyLoader, SweepValuesThatShareACaseFolderAreRefused) {
  const ModelError twice = load_error("variants:\n" + kVariant +
                                      "sweep: {k: [100 N/m, 200 N/m, 100 N/m]}\n"
                                      "metrics: [{output: x}]\n");
  EXPECT_EQ(twice.where().line, 3);
  EXPECT_TRUE(contains(twice.what(), "'k' lists '100 N/m' twice (first at")) << twice.what();
  const ModelError same_folder = load_error("variants:\n" + kVariant +
                                            "repeats: {road.rise_time: [20 ms, 20ms]}\n"
                                            "metrics: [{output: x}]\n");
  EXPECT_TRUE(contains(same_folder.what(), "the values '20 ms' (at")) << same_folder.what();
  EXPECT_TRUE(contains(same_folder.what(), "give the same case folder name")) << same_folder.what();
}

TEST(StudyLoader, TheStudiesOfTheRepositoryStillLoad) {
  for (const auto& entry :
       fs::directory_iterator(std::string(HPSIM_SOURCE_DIR) + "/models/studies")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_study(entry.path().string())) << entry.path();
  }
}

class CaseResults : public hpsim::testing::TemporaryFolderTest {
 protected:
  void SetUp() override {
    TemporaryFolderTest::SetUp();
    study_ =
        load_study_from_string("variants:\n" + kVariant +
                                   "metrics: [{output: x, name: x_rms}, {output: x, name: x_max, "
                                   "statistic: max}]\n",
                               kStudyPath);
    case_ = study_.cases().at(0);
    fs::create_directories(case_folder());
  }
  fs::path case_folder() const { return folder_ / "cases" / case_.name; }
  // read_case() of the case after `file` in its folder is given `text`.
  std::optional<CaseResult> read_with(const std::string& file, const std::string& text) {
    std::ofstream(case_folder() / file, std::ios::binary) << text;
    return read_case(study_, case_, folder_.string());
  }

  Study study_;
  StudyCase case_;
};

TEST_F(CaseResults, ACompleteMetricsFileIsRead) {
  const auto result = read_with("metrics.csv", "metric,unit,value\nx_rms,m,0.5\nx_max,m,nan\n");
  ASSERT_TRUE(result);
  EXPECT_TRUE(result->ok);
  EXPECT_EQ(result->values.at(0), 0.5);
  EXPECT_TRUE(std::isnan(result->values.at(1)));
}

// Units are written by csv_field(): one with a comma is quoted, and reads back whole.
TEST_F(CaseResults, AQuotedUnitIsReadWhole) {
  const auto result =
      read_with("metrics.csv", "metric,unit,value\nx_rms,\"N,m\",0.5\nx_max,m,0.7\n");
  ASSERT_TRUE(result);
  EXPECT_TRUE(result->ok) << result->error;
  EXPECT_EQ(result->units.at(0), "N,m");
  EXPECT_EQ(result->values.at(0), 0.5);
}

// A killed run or a full disk: the case must run again (its result is not ok), and what
// is wrong is named by file and line; never an exception.
TEST_F(CaseResults, ADamagedMetricsFileIsNamedByFileAndLine) {
  const std::string file = (case_folder() / "metrics.csv").string();
  const std::vector<std::pair<std::string, std::string>> damaged = {
      {"metric,unit,value\nx_rms,m,0.5\nx_max,m,0.7", file + ": cut short"},
      {"metric,unit,value\nx_rms,m,0.5\nx_max,m,0.7x\n", file + ":3: the value '0.7x'"},
      {"metric,unit,value\nx_rms,m,0.5\nx_max,m,\n", file + ":3: the value ''"},
      {"metric,unit,value\nx_rms,m\nx_max,m,0.7\n", file + ":2: 'x_rms,m' is not"},
      {"metric,unit\nx_rms,m,0.5\nx_max,m,0.7\n", file + ":1: the header is 'metric,unit'"},
      {"", file + ": cut short"},
  };
  for (const auto& [text, expected] : damaged) {
    std::optional<CaseResult> result;
    EXPECT_NO_THROW(result = read_with("metrics.csv", text)) << text;
    ASSERT_TRUE(result) << text;
    EXPECT_FALSE(result->ok) << text;
    EXPECT_TRUE(contains(result->error, expected)) << text << " -> " << result->error;
  }
}

TEST_F(CaseResults, AnErrorFileCutShortIsDamagedToo) {
  const auto result = read_with("error.txt", "");
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->ok);
  EXPECT_TRUE(contains(result->error, "error.txt: cut short")) << result->error;
}

TEST_F(CaseResults, TheSummaryListsADamagedCaseInsteadOfThrowing) {
  std::ofstream(case_folder() / "metrics.csv") << "metric,unit,value\nx_rms,m,abc\n";
  int missing = 0;
  EXPECT_NO_THROW(missing = write_summary(study_, {folder_.string()}, folder_.string()));
  EXPECT_EQ(missing, 1);
  std::ifstream in(folder_ / "summary.md");
  std::stringstream markdown;
  markdown << in.rdbuf();
  EXPECT_TRUE(
      contains(markdown.str(), "- a: damaged result: " + (case_folder() / "metrics.csv").string() +
                                   ":2: the value 'abc' is not a number"))
      << markdown.str();
}

// SIGINT or SIGTERM during a batch's start-up or a merge: the loops over cases stop.
TEST_F(CaseResults, CaseListsAndSummariesStopWhenInterrupted) {
  request_interruption(SIGTERM);
  EXPECT_THROW(study_.cases(), InterruptedError);
  EXPECT_THROW(write_summary(study_, {folder_.string()}, folder_.string()), InterruptedError);
  EXPECT_THROW(load_variant_plugins(study_), InterruptedError);
  clear_interruption();
  EXPECT_FALSE(fs::exists(folder_ / "summary.csv"));
}

}  // namespace
}  // namespace hpsim
