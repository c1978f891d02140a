// Every input a fuzz target crashed on, or that was otherwise hostile to it
// (tests/fuzz/regressions/<target>/), gives a located user error or a valid result in the
// regular build too, called as the fuzz target calls it. Inputs too large to keep in the
// tree are generated here.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/assembly/system.hpp"
#include "framework/core/expression.hpp"
#include "framework/core/units.hpp"
#include "framework/netlist/netlist.hpp"
#include "study/study.hpp"
#include "tests/fuzz/exercise_netlist.hpp"

namespace hpsim {
namespace {

namespace fs = std::filesystem;

struct Input {
  std::string name;
  std::string text;
};

// The inputs of regressions/<target>/; a missing or empty folder fails the test, which
// would otherwise pass on nothing.
std::vector<Input> inputs_of(const std::string& target) {
  std::vector<Input> inputs;
  const fs::path folder = fs::path(HPSIM_SOURCE_DIR) / "tests/fuzz/regressions" / target;
  if (!fs::is_directory(folder)) {
    ADD_FAILURE() << "no folder " << folder;
    return inputs;
  }
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::ifstream file(entry.path(), std::ios::binary);
    std::stringstream text;
    text << file.rdbuf();
    inputs.push_back({entry.path().filename().string(), text.str()});
  }
  EXPECT_FALSE(inputs.empty()) << "no inputs in " << folder;
  return inputs;
}

// As fuzz_netlist: a netlist in models/quarter_car/ that loads is assembled and its
// residual and Jacobian evaluated; one that does not gives a located ModelError.
void expect_located_error_or_model(const Input& input) {
  SCOPED_TRACE(input.name);
  try {
    fuzz::exercise_netlist(input.text);
  } catch (const ModelError& error) {
    EXPECT_NE(std::string(error.what()).find(".yaml:"), std::string::npos) << error.what();
    EXPECT_GT(error.where().line, 0) << error.what();
    EXPECT_LT(error.message().size(), 4000u) << error.message().substr(0, 4000);
  }
}

TEST(FuzzRegressions, StudiesGiveALocatedErrorOrAStudy) {
  const auto inputs = inputs_of("study");
  EXPECT_GE(inputs.size(), 3u);
  for (const Input& input : inputs) {
    try {
      load_study_from_string(input.text,
                             std::string(HPSIM_SOURCE_DIR) + "/models/studies/fuzz.yaml");
    } catch (const ModelError& error) {
      EXPECT_NE(std::string(error.what()).find("fuzz.yaml:"), std::string::npos) << error.what();
      EXPECT_GT(error.where().line, 0) << error.what();
    } catch (const UnitError&) {
    }
  }
}

TEST(FuzzRegressions, NetlistsGiveALocatedErrorOrAModel) {
  for (const Input& input : inputs_of("netlist")) expect_located_error_or_model(input);
}

TEST(FuzzRegressions, GeneratedNetlistsGiveALocatedErrorOrAModel) {
  const std::string body = R"(components:
  ground: {type: translational.ground}
  body: {type: translational.mass, mass: $p0}
connections:
  - [ground.p, body.p]
)";
  // 7000 parameters each naming the next overflowed the stack.
  std::string chain = "parameters:\n";
  for (int i = 0; i < 7000; ++i) {
    chain += "  p" + std::to_string(i) + ": $p" + std::to_string(i + 1) + "\n";
  }
  chain += "  p7000: 2 kg\n";
  expect_located_error_or_model({"chain of 7000 parameters", chain + body});
  const std::string flow_nesting = std::string(100000, '[') + std::string(100000, ']');
  expect_located_error_or_model({"YAML nested 100000 deep", "parameters: " + flow_nesting});
  const std::string parentheses = std::string(100000, '(') + "1 kg" + std::string(100000, ')');
  expect_located_error_or_model(
      {"expression nested 100000 deep", "parameters: {p0: \"" + parentheses + "\"}\n" + body});
  expect_located_error_or_model(
      {"100000 minus signs",
       "parameters: {p0: \"" + std::string(100000, '-') + "1 kg\"}\n" + body});
}

// Values are finite: an overflow is an error, never an infinity handed on.
void expect_finite(double value, const std::string& text) {
  EXPECT_TRUE(std::isfinite(value)) << "'" << text << "' gave " << value;
}

TEST(FuzzRegressions, UnitsGiveAUnitErrorOrAFiniteValue) {
  for (const Input& input : inputs_of("units")) {
    try {
      expect_finite(parse_unit(input.text).value, input.name);
    } catch (const UnitError&) {
    }
    try {
      expect_finite(parse_quantity(input.text).value, input.name);
    } catch (const UnitError&) {
    }
    try {
      expect_finite(parse_value_as(input.text, "N*s/m"), input.name);
    } catch (const UnitError&) {
    }
  }
}

TEST(FuzzRegressions, ExpressionsGiveTheirErrorOrAFiniteValue) {
  // The parameters fuzz_expression gives.
  const ParameterResolver resolve = [](std::string_view name) -> std::optional<Quantity> {
    if (name == "a") return parse_quantity("7 MPa");
    if (name == "b") return parse_quantity("0.5");
    return std::nullopt;
  };
  for (const Input& input : inputs_of("expression")) {
    try {
      expect_finite(evaluate_expression(input.text, resolve).value, input.name);
    } catch (const ExpressionError&) {
    } catch (const UnitError&) {
    }
  }
}

}  // namespace
}  // namespace hpsim
