// Every input a fuzz target ever crashed on (tests/fuzz/regressions/<target>/) loads into
// a located user error or a valid result, in the regular build too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/expression.hpp"
#include "framework/netlist.hpp"
#include "framework/study.hpp"
#include "framework/units.hpp"

namespace hpsim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> inputs_of(const std::string& target) {
  std::vector<std::string> texts;
  const fs::path folder = fs::path(HPSIM_SOURCE_DIR) / "tests/fuzz/regressions" / target;
  if (!fs::exists(folder)) return texts;
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::ifstream file(entry.path(), std::ios::binary);
    std::stringstream text;
    text << file.rdbuf();
    texts.push_back(text.str());
  }
  return texts;
}

TEST(FuzzRegressions, StudiesGiveALocatedErrorOrAStudy) {
  const auto texts = inputs_of("study");
  EXPECT_GE(texts.size(), 3u);
  for (const std::string& text : texts) {
    try {
      load_study_from_string(text, std::string(HPSIM_SOURCE_DIR) + "/models/studies/fuzz.yaml");
    } catch (const ModelError& error) {
      EXPECT_NE(std::string(error.what()).find("fuzz.yaml:"), std::string::npos) << error.what();
      EXPECT_GT(error.where().line, 0) << error.what();
    } catch (const UnitError&) {
    }
  }
}

TEST(FuzzRegressions, NetlistsGiveALocatedErrorOrAModel) {
  for (const std::string& text : inputs_of("netlist")) {
    try {
      load_model_from_string(text, std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/fuzz.yaml");
    } catch (const ModelError& error) {
      EXPECT_NE(std::string(error.what()).find(".yaml:"), std::string::npos) << error.what();
    } catch (const UnitError&) {
    } catch (const ExpressionError&) {
    }
  }
}

TEST(FuzzRegressions, UnitsAndExpressionsGiveTheirErrors) {
  for (const std::string& text : inputs_of("units")) {
    try {
      parse_quantity(text);
    } catch (const UnitError&) {
    }
  }
  const ParameterResolver none = [](std::string_view) { return std::optional<Quantity>(); };
  for (const std::string& text : inputs_of("expression")) {
    try {
      evaluate_expression(text, none);
    } catch (const ExpressionError&) {
    } catch (const UnitError&) {
    }
  }
}

}  // namespace
}  // namespace hpsim
