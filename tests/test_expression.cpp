#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "framework/core/expression.hpp"

namespace hpsim {
namespace {

Quantity evaluate(std::string_view text) { return evaluate_expression(text, ParameterResolver{}); }

// A resolver over a few parameters, some of them with qualified names.
Quantity evaluate_with_parameters(std::string_view text) {
  static const std::map<std::string, Quantity, std::less<>> parameters = {
      {"area", parse_quantity("20 cm^2")},       {"d", parse_quantity("60 mm")},
      {"p0", parse_quantity("70 bar")},          {"n", Quantity{3.0, {}}},
      {"pump.flow", parse_quantity("12 L/min")}, {"zero", Quantity{0.0, {}}},
  };
  return evaluate_expression(text, [](std::string_view name) -> std::optional<Quantity> {
    const auto found = parameters.find(name);
    if (found == parameters.end()) return std::nullopt;
    return found->second;
  });
}

double number(std::string_view text) {
  const Quantity quantity = evaluate(text);
  EXPECT_TRUE(quantity.dimension.dimensionless()) << text;
  return quantity.value;
}

std::string dimension(std::string_view text) { return evaluate(text).dimension.to_string(); }

// Expects an ExpressionError at `column` whose message contains `fragment`.
void expect_error(std::string_view text, const std::string& fragment, std::size_t column) {
  const std::string_view shown = text.substr(0, 60);  // some inputs are 100k characters
  try {
    evaluate_with_parameters(text);
    ADD_FAILURE() << "'" << shown << "' did not throw";
  } catch (const ExpressionError& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos)
        << "'" << shown << "': message '" << error.what() << "' lacks '" << fragment << "'";
    EXPECT_EQ(error.column(), column) << "'" << shown << "': " << error.what();
  }
}

TEST(Expression, Precedence) {
  EXPECT_DOUBLE_EQ(number("1 + 2*3"), 7);
  EXPECT_DOUBLE_EQ(number("(1 + 2)*3"), 9);
  EXPECT_DOUBLE_EQ(number("10 - 4 - 3"), 3);
  EXPECT_DOUBLE_EQ(number("8/4/2"), 1);
  EXPECT_DOUBLE_EQ(number("-2^2"), -4);
  EXPECT_DOUBLE_EQ(number("(-2)^2"), 4);
  EXPECT_DOUBLE_EQ(number("2^3^2"), 512);
  EXPECT_DOUBLE_EQ(number("2^-1"), 0.5);
  EXPECT_DOUBLE_EQ(number("-3 - -3"), 0);
  EXPECT_DOUBLE_EQ(number("+4 * -0.5"), -2);
  EXPECT_DOUBLE_EQ(number("2*3^2"), 18);
}

TEST(Expression, NumberLiterals) {
  EXPECT_DOUBLE_EQ(number("1e-3"), 1e-3);
  EXPECT_DOUBLE_EQ(number("2.5E6"), 2.5e6);
  EXPECT_DOUBLE_EQ(number(".5"), 0.5);
  EXPECT_DOUBLE_EQ(number("5."), 5);
  EXPECT_DOUBLE_EQ(number("1e+2"), 100);
  EXPECT_DOUBLE_EQ(number("  42  "), 42);
}

TEST(Expression, UnitJuxtapositionBindsTighterThanProducts) {
  Quantity speed = evaluate("2 m / 4 s");
  EXPECT_DOUBLE_EQ(speed.value, 0.5);
  EXPECT_EQ(speed.dimension.to_string(), "m*s^-1");

  EXPECT_DOUBLE_EQ(evaluate("6000 N*s/m").value, 6000);
  EXPECT_EQ(dimension("6000 N*s/m"), "kg*s^-1");
  EXPECT_DOUBLE_EQ(evaluate("50 cm^3").value, 5e-5);  // ^ applies to the unit symbol
  EXPECT_EQ(dimension("50 cm^3"), "m^3");
  EXPECT_DOUBLE_EQ(evaluate("12 L/min + 3 L/min").value, 15e-3 / 60);
  EXPECT_DOUBLE_EQ(evaluate("100 km/h").value, 100000.0 / 3600);
  EXPECT_DOUBLE_EQ(evaluate("5m").value, 5);  // spaces are optional
  EXPECT_DOUBLE_EQ(evaluate("2 s^-2").value, 2);
  EXPECT_EQ(dimension("2 s^-2"), "s^-2");
  EXPECT_DOUBLE_EQ(evaluate("2*30 mm").value, 0.06);
  EXPECT_DOUBLE_EQ(evaluate("1 L/min/bar").value, 1e-3 / 60 / 1e5);
  EXPECT_DOUBLE_EQ(evaluate("40%").value, 0.4);
}

TEST(Expression, BareUnitSymbolsHaveValueOne) {
  EXPECT_EQ(dimension("1/s"), "s^-1");
  const Quantity omega = evaluate("2*pi*rad/s");
  EXPECT_DOUBLE_EQ(omega.value, 2 * std::numbers::pi);
  EXPECT_EQ(omega.dimension.to_string(), "s^-1");
  EXPECT_DOUBLE_EQ(evaluate("3 * min").value, 180);  // "min" without '(' is the minute
  EXPECT_DOUBLE_EQ(evaluate("kg*m^2").value, 1);
}

TEST(Expression, References) {
  EXPECT_DOUBLE_EQ(evaluate_with_parameters("2*$area").value, 4e-3);
  EXPECT_EQ(evaluate_with_parameters("2*$area").dimension.to_string(), "m^2");
  EXPECT_DOUBLE_EQ(evaluate_with_parameters("0.5 * $d^2").value, 0.5 * 0.06 * 0.06);
  EXPECT_DOUBLE_EQ(evaluate_with_parameters("($p0 + 2 bar) / 2").value, 36e5);
  EXPECT_DOUBLE_EQ(evaluate_with_parameters("$pump.flow * 1 min").value, 12e-3);
  EXPECT_EQ(evaluate_with_parameters("$pump.flow * 1 min").dimension.to_string(), "m^3");
  EXPECT_NEAR(evaluate_with_parameters("sqrt(4*$area/pi)").value, 0.0504627, 1e-6);
  EXPECT_DOUBLE_EQ(evaluate_with_parameters("2^$n").value, 8);
  EXPECT_DOUBLE_EQ(evaluate_with_parameters("$d^$n").value, 0.06 * 0.06 * 0.06);
}

TEST(Expression, UnknownReference) {
  expect_error("1 + $nope", "unknown parameter '$nope'", 4);
  // An empty resolver knows nothing.
  EXPECT_THROW(evaluate("$area"), ExpressionError);
}

TEST(Expression, HasReferences) {
  EXPECT_TRUE(expression_has_references("2*$area"));
  EXPECT_TRUE(expression_has_references("$a.b"));
  EXPECT_FALSE(expression_has_references("2 m / 4 s"));
  EXPECT_FALSE(expression_has_references("5 $"));
  EXPECT_FALSE(expression_has_references(""));
}

TEST(Expression, PlainNumberFlag) {
  EXPECT_TRUE(evaluate_expression_detailed("2*pi + 1", {}).plain_number);
  EXPECT_FALSE(evaluate_expression_detailed("2 rad", {}).plain_number);
  EXPECT_FALSE(evaluate_expression_detailed("g_n", {}).plain_number);
}

TEST(Expression, Functions) {
  const Quantity root = evaluate("sqrt(4 m^2)");
  EXPECT_DOUBLE_EQ(root.value, 2);
  EXPECT_EQ(root.dimension.to_string(), "m");
  EXPECT_EQ(dimension("sqrt(1 m^2/s^-4)"), "m*s^2");
  EXPECT_DOUBLE_EQ(evaluate("abs(-3 m)").value, 3);
  EXPECT_EQ(dimension("abs(-3 m)"), "m");
  EXPECT_DOUBLE_EQ(number("exp(0)"), 1);
  EXPECT_DOUBLE_EQ(number("log(exp(2))"), 2);
  EXPECT_DOUBLE_EQ(number("sin(90 deg)"), 1);
  EXPECT_DOUBLE_EQ(number("cos(0)"), 1);
  EXPECT_DOUBLE_EQ(number("tan(45 deg)"), std::tan(std::numbers::pi / 4));
  EXPECT_DOUBLE_EQ(number("atan(1)"), std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(number("tanh(0)"), 0);
  EXPECT_DOUBLE_EQ(evaluate("min(1 m, 20 cm)").value, 0.2);
  EXPECT_DOUBLE_EQ(evaluate("max(1 m, 20 cm)").value, 1);
  EXPECT_DOUBLE_EQ(evaluate("pow(3 m, 2)").value, 9);
  EXPECT_EQ(dimension("pow(3 m, 2)"), "m^2");
  EXPECT_DOUBLE_EQ(number("pow(2, 0.5)"), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(number("pi"), std::numbers::pi);
  EXPECT_DOUBLE_EQ(evaluate("g_n").value, 9.80665);
  EXPECT_EQ(dimension("g_n"), "m*s^-2");
  EXPECT_DOUBLE_EQ(evaluate("16000 kg * g_n").value, 16000 * 9.80665);
}

TEST(Expression, DimensionErrors) {
  expect_error("1 m + 1 s", "cannot add s to m", 4);
  expect_error("2 bar - 1 m", "cannot subtract m from Pa", 6);
  expect_error("sqrt(1 m^3)", "sqrt of m^3", 0);
  expect_error("exp(1 m)", "dimensionless argument, not m", 0);
  expect_error("min(1 m, 1 s)", "different dimensions m and s", 0);
  expect_error("(2 m)^0.5", "must be an integer, not 0.5", 5);
  expect_error("2^(1 m)", "exponent must be dimensionless, not m", 1);
  expect_error("m^1e6", "exponent", 1);
  // A number directly after ^ takes no unit, so the stray unit is reported as such.
  expect_error("5 m^2 kg", "missing operator before 'kg'", 6);
  expect_error("m^(2 kg)", "exponent must be dimensionless, not kg", 1);
}

TEST(Expression, SyntaxErrorsWithColumns) {
  expect_error("", "empty expression", 0);
  expect_error("$area $d", "missing operator before '$d'", 6);
  expect_error("2 pi", "missing operator before 'pi'", 2);
  expect_error("5 MPa extra", "missing operator before 'extra'", 6);
  expect_error("2 * foo", "unknown unit 'foo'", 4);
  expect_error("2 Nm", "unknown unit 'Nm'", 2);
  expect_error("1.2.3", "malformed number '1.2.3'", 0);
  expect_error("1 + .", "malformed number '.'", 4);
  expect_error("3 m^", "expression ends where a value was expected", 4);
  expect_error("(1 + 2", "missing ')' for '(' at column 0", 6);
  expect_error("1 + 2)", "unexpected ')'", 5);
  expect_error("2 * * 3", "expected a value, not '*'", 4);
  expect_error("2 # 3", "unexpected character '#'", 2);
  expect_error("2 \x01", "unexpected character '\\x01'", 2);
  expect_error("$", "expected a parameter name after '$'", 0);
  expect_error("$1", "expected a parameter name after '$'", 0);
  expect_error("foo(1)", "unknown function 'foo'", 0);
  expect_error("pi(1)", "'pi' is not a function", 0);
  expect_error("1 + sqrt", "function 'sqrt' needs '('", 4);
  expect_error("min(1)", "function 'min' takes 2 arguments, not 1", 0);
  expect_error("sqrt(1, 2)", "function 'sqrt' takes 1 argument, not 2", 0);
  expect_error("sqrt()", "expected a value, not ')'", 5);
  expect_error("1e999", "number out of range", 0);
}

TEST(Expression, NonFiniteValues) {
  expect_error("1/0", "division by zero: 1 / 0", 1);
  expect_error("1 m / $zero", "division by zero: 1 m / 0", 4);
  expect_error("1/(1/0)", "division by zero", 4);  // caught where it happens, not hidden later
  expect_error("log(0)", "log(0) is not finite (-inf)", 0);
  expect_error("sqrt(-1)", "sqrt(-1) is not a number (NaN)", 0);
  expect_error("10^400", "10^400 overflows: it is about 1e+400", 2);
  expect_error("1e300 * 1e300", "1e+300 * 1e+300 overflows: it is about 1e+600", 6);
}

TEST(Expression, DeepNestingIsAnErrorNotACrash) {
  const std::string ok = std::string(150, '(') + "1" + std::string(150, ')');
  EXPECT_DOUBLE_EQ(number(ok), 1);
  const std::string deep = std::string(100000, '(') + "1" + std::string(100000, ')');
  expect_error(deep, "nested too deeply", 200);  // level 201 starts at column 200
  std::string minuses(100000, '-');
  expect_error(minuses + "1", "nested too deeply", 200);
  std::string tower = "2";
  for (int i = 0; i < 50000; ++i) tower += "^2";
  EXPECT_THROW(evaluate(tower), ExpressionError);
  std::string calls;
  for (int i = 0; i < 50000; ++i) calls += "abs(";
  EXPECT_THROW(evaluate(calls + "1"), ExpressionError);
}

TEST(Expression, LongFlatExpressionsAreFine) {
  std::string sum = "0";
  for (int i = 0; i < 100000; ++i) sum += " + 1";
  EXPECT_DOUBLE_EQ(number(sum), 100000);
  std::string product = "1 m";
  for (int i = 0; i < 5000; ++i) product += " * m";
  EXPECT_THROW(evaluate(product), ExpressionError);  // exponent beyond Dimension::kMaxExponent
}

// A cheap stand-in for fuzzing: random token soup must only ever produce a value or
// an ExpressionError.
TEST(Expression, RandomInputOnlyThrowsExpressionError) {
  static const char* const kPieces[] = {
      "1", "2.5",   "1e3", ".",        "e",    "+", "-",     "*",    "/",    "^",     "(",  ")",
      ",", " ",     "$d",  "$",        "m",    "s", "kg",    "min",  "min(", "sqrt(", "pi", "g_n",
      "%", "1e999", "0",   "\xC2\xB5", "\xff", "#", "$area", "pow(", "mm",   "abs(",  "_",  "x",
  };
  std::mt19937 random(12345);
  std::uniform_int_distribution<std::size_t> pick(0, std::size(kPieces) - 1);
  std::uniform_int_distribution<int> length(0, 24);
  for (int trial = 0; trial < 20000; ++trial) {
    std::string text;
    for (int i = length(random); i > 0; --i) text += kPieces[pick(random)];
    try {
      const Quantity result = evaluate_with_parameters(text);
      EXPECT_TRUE(std::isfinite(result.value)) << text;
    } catch (const ExpressionError& error) {
      EXPECT_LE(error.column(), text.size()) << text;
    }
  }
}

TEST(Expression, UnitAfterParenthesesAppliesToTheGroup) {
  const Quantity period = evaluate_expression("(1/3) s", nullptr);
  EXPECT_NEAR(period.value, 1.0 / 3.0, 1e-15);
  EXPECT_EQ(period.dimension, parse_unit("s").dimension);
  const Quantity area = evaluate_expression("(2 + 3) mm^2", nullptr);
  EXPECT_NEAR(area.value, 5e-6, 1e-20);
  EXPECT_EQ(area.dimension, parse_unit("m^2").dimension);
  // A constant or a call after the parenthesis is not a unit: "(2) pi" lacks an operator.
  EXPECT_THROW(evaluate_expression("(2) pi", nullptr), ExpressionError);
}

// Items of an item expression: a.x in m, b.v in m/s, c.p in Pa; how often each was asked.
struct Items {
  std::map<std::string, int, std::less<>> asked;
  ItemExpression compile(std::string_view text) {
    return ItemExpression(text, ParameterResolver{}, [this](std::string_view name, std::size_t) {
      ++asked[std::string(name)];
      if (name == "a.x") return parse_unit("m").dimension;
      if (name == "b.v") return parse_unit("m/s").dimension;
      if (name == "c.p") return parse_unit("Pa").dimension;
      throw std::invalid_argument("no item " + std::string(name));
    });
  }
};

TEST(ItemExpression, EvaluatesAndDifferentiatesOverItsItems) {
  Items items;
  const ItemExpression travel = items.compile("1000 * (a.x - 2 mm) + a.x * abs(b.v) * 1 s/m");
  EXPECT_EQ(travel.items(), (std::vector<std::string>{"a.x", "b.v"}));
  EXPECT_EQ(items.asked["a.x"], 1);  // once, though named twice
  EXPECT_EQ(travel.dimension(), parse_unit("m").dimension);
  const std::vector<double> at{0.03, -2.0};
  EXPECT_DOUBLE_EQ(travel.evaluate(at), 1000 * (0.03 - 0.002) + 0.03 * 2.0);
  const std::vector<double> slopes = travel.gradient(at);
  EXPECT_DOUBLE_EQ(slopes[0], 1000 + 2.0);
  EXPECT_DOUBLE_EQ(slopes[1], -0.03);  // d|v|/dv = -1 for v < 0

  const ItemExpression speed = items.compile("sqrt(a.x^2 / (1 s)^2 + b.v^2) - max(b.v, 0 m/s)");
  EXPECT_EQ(speed.dimension(), parse_unit("m/s").dimension);
  const std::vector<double> point{3.0, 4.0};
  EXPECT_DOUBLE_EQ(speed.evaluate(point), 5.0 - 4.0);
  EXPECT_DOUBLE_EQ(speed.gradient(point)[0], 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(speed.gradient(point)[1], 4.0 / 5.0 - 1.0);

  // A dimensionless base may take an exponent that depends on items.
  const ItemExpression growth = items.compile("exp(b.v / (1 m/s))^(a.x / 1 m)");
  EXPECT_DOUBLE_EQ(growth.evaluate({2.0, 0.5}), std::exp(1.0));
  EXPECT_NEAR(growth.gradient({2.0, 0.5})[0], 0.5 * std::exp(1.0), 1e-15);
}

TEST(ItemExpression, EvaluationIsPlainArithmeticButCompilationChecks) {
  Items items;
  // At run time a value may pass a singularity: recorded as it is, not an error.
  const ItemExpression ratio = items.compile("c.p / (a.x * 1 Pa/m)");
  EXPECT_TRUE(std::isinf(ratio.evaluate({1e5, 0.0})));
  EXPECT_TRUE(std::isnan(items.compile("sqrt(c.p / 1 Pa)").evaluate({-1.0})));
  // What holds no item is checked when compiled, as a parameter's value is.
  const auto message = [&](std::string_view text) {
    try {
      items.compile(text);
    } catch (const ExpressionError& error) {
      return std::to_string(error.column()) + ": " + error.what();
    }
    return std::string("compiled");
  };
  EXPECT_EQ(message("a.x + 1 / 0 * 1 m"), "8: division by zero: 1 / 0");
  EXPECT_EQ(message("c.p - a.x"), "4: cannot subtract m from Pa");
  EXPECT_EQ(message("a.x^b.v"), "3: exponent must be dimensionless, not m/s");
  EXPECT_EQ(message("a.x^(b.v / (1 m/s))"),
            "3: exponent of a quantity with dimension m must be a number, not depend on an item");
  EXPECT_EQ(message("min(a.x, c.p)"), "0: arguments of 'min' have different dimensions m and Pa");
  EXPECT_EQ(message("sin(a.x)"), "0: function 'sin' needs a dimensionless argument, not m");
  EXPECT_EQ(message("3 a.x"), "2: missing operator before 'a.x'");
  EXPECT_THROW(items.compile("a.x + d.q"), std::invalid_argument);  // the resolver's own error
  // In a parameter's value a dotted name is no item.
  expect_error("2 * body.z", "unknown unit 'body.z'", 4);
}

}  // namespace
}  // namespace hpsim
