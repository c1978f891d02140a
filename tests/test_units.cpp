#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "framework/core/units.hpp"

namespace hpsim {
namespace {

// Expects `call` to throw UnitError whose message contains every fragment in `parts`.
template <typename Call>
UnitError expect_unit_error(Call call, std::initializer_list<std::string> parts) {
  try {
    call();
  } catch (const UnitError& error) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(error.what()).find(part), std::string::npos)
          << "message '" << error.what() << "' lacks '" << part << "'";
    }
    return error;
  }
  ADD_FAILURE() << "no UnitError thrown";
  return UnitError("", 0);
}

void expect_relative(double actual, double expected) {
  EXPECT_NEAR(actual, expected, std::abs(expected) * 1e-12) << "expected " << expected;
}

struct UnitCase {
  std::string text;       // "<number> <unit>"
  double number;          // the number as written
  std::string unit;       // the unit as written
  double value_in_si;     // the whole quantity in SI
  std::string dimension;  // Dimension::to_string of the SI result
};

const UnitCase kCases[] = {
    {"5.3 MPa", 5.3, "MPa", 5.3e6, "kg*m^-1*s^-2"},
    {"70 bar", 70, "bar", 7e6, "kg*m^-1*s^-2"},
    {"12 L/min", 12, "L/min", 2e-4, "m^3*s^-1"},
    {"1 L/min/bar", 1, "L/min/bar", 1e-3 / 60 / 1e5, "kg^-1*m^4*s"},
    {"50 cm^3", 50, "cm^3", 5e-5, "m^3"},
    {"2 L", 2, "L", 2e-3, "m^3"},
    {"60 mm", 60, "mm", 0.06, "m"},
    {"20 cm^2", 20, "cm^2", 2e-3, "m^2"},
    {"74000 N/m", 74000, "N/m", 74000, "kg*s^-2"},
    {"6000 N*s/m", 6000, "N*s/m", 6000, "kg*s^-1"},
    {"16000 kg", 16000, "kg", 16000, "kg"},
    {"1 ms", 1, "ms", 1e-3, "s"},
    {"2 Hz", 2, "Hz", 2, "s^-1"},
    {"90 deg", 90, "deg", std::numbers::pi / 2, "1"},
    {"32 cSt", 32, "cSt", 3.2e-5, "m^2*s^-1"},
    {"1.5 GPa", 1.5, "GPa", 1.5e9, "kg*m^-1*s^-2"},
    {"80000 N*m/rad", 80000, "N*m/rad", 80000, "kg*m^2*s^-2"},
    {"9.81 m/s^2", 9.81, "m/s^2", 9.81, "m*s^-2"},
    {"100 km/h", 100, "km/h", 100000.0 / 3600, "m*s^-1"},
    {"3 mL", 3, "mL", 3e-6, "m^3"},
    {"250 mbar", 250, "mbar", 25000, "kg*m^-1*s^-2"},
    {"7.5 kW", 7.5, "kW", 7500, "kg*m^2*s^-3"},
    {"5 kN", 5, "kN", 5000, "kg*m*s^-2"},
    {"1500 rpm", 1500, "rpm", 50 * std::numbers::pi, "s^-1"},
    {"2 rev", 2, "rev", 4 * std::numbers::pi, "1"},
    {"3 min", 3, "min", 180, "s"},
    {"1.5 h", 1.5, "h", 5400, "s"},
    {"40 %", 40, "%", 0.4, "1"},
    {"40 percent", 40, "percent", 0.4, "1"},
    {"8 \xC2\xB5m", 8, "\xC2\xB5m", 8e-6, "m"},
    {"8 um", 8, "um", 8e-6, "m"},
    {"300 K", 300, "K", 300, "K"},
    {"2 mol", 2, "mol", 2, "mol"},
    {"4 A", 4, "A", 4, "A"},
    {"5 J", 5, "J", 5, "kg*m^2*s^-2"},
    {"1 hPa", 1, "hPa", 100, "kg*m^-1*s^-2"},
    {"3 dam", 3, "dam", 30, "m"},
    {"2 nm", 2, "nm", 2e-9, "m"},
    {"1 St", 1, "St", 1e-4, "m^2*s^-1"},
    {"1 l", 1, "l", 1e-3, "m^3"},
};

TEST(Units, ParsesEveryListedUnitToSI) {
  for (const UnitCase& c : kCases) {
    SCOPED_TRACE(c.text);
    const Quantity quantity = parse_quantity(c.text);
    expect_relative(quantity.value, c.value_in_si);
    EXPECT_EQ(quantity.dimension.to_string(), c.dimension);
  }
}

TEST(Units, RoundTripsThroughTheUnitScale) {
  for (const UnitCase& c : kCases) {
    SCOPED_TRACE(c.text);
    const Quantity unit = parse_unit(c.unit);
    expect_relative(parse_value_as(c.text, c.unit) / unit.value, c.number);
    EXPECT_EQ(unit.dimension, parse_quantity(c.text).dimension);
  }
}

TEST(Units, LitrePerMinutePerBarValue) {
  EXPECT_NEAR(parse_quantity("1 L/min/bar").value, 1.6667e-10, 1e-14);
}

TEST(Units, DimensionToString) {
  EXPECT_EQ(Dimension{}.to_string(), "1");
  EXPECT_EQ(parse_unit("Pa").dimension.to_string(), "kg*m^-1*s^-2");
  EXPECT_EQ(parse_unit("m^3/s").dimension.to_string(), "m^3*s^-1");
  EXPECT_EQ(parse_unit("K*A*mol").dimension.to_string(), "K*A*mol");
  EXPECT_EQ(parse_unit("m/m").dimension.to_string(), "1");
}

TEST(Units, DimensionArithmetic) {
  const Dimension length = parse_unit("m").dimension;
  const Dimension time = parse_unit("s").dimension;
  EXPECT_EQ((length / time.pow(2)).to_string(), "m*s^-2");
  EXPECT_EQ((length * length).pow(-1), parse_unit("m^-2").dimension);
  EXPECT_TRUE((length / length).dimensionless());
  EXPECT_THROW(length.pow(Dimension::kMaxExponent + 1), UnitError);
  EXPECT_THROW(length.pow(2'000'000'000), UnitError);
}

TEST(Units, ParseUnitForms) {
  EXPECT_TRUE(parse_unit("").dimension.dimensionless());
  EXPECT_EQ(parse_unit("1").value, 1.0);
  EXPECT_EQ(parse_unit("1/s").dimension, parse_unit("Hz").dimension);
  expect_relative(parse_unit("s^-2").value, 1.0);
  EXPECT_EQ(parse_unit("s^-2").dimension.to_string(), "s^-2");
  EXPECT_EQ(parse_unit("kg*m^2").dimension.to_string(), "kg*m^2");
  EXPECT_EQ(parse_unit("N * m").dimension, parse_unit("J").dimension);
  EXPECT_EQ(parse_unit("rad/s").dimension.to_string(), "s^-1");
  expect_relative(parse_unit("m^+2").value, 1.0);
  expect_relative(parse_unit("km^2").value, 1e6);  // the power applies to the prefixed unit
}

TEST(Units, ExactSymbolBeatsPrefix) {
  expect_relative(parse_unit("min").value, 60);   // minute, not milli-inch
  expect_relative(parse_unit("mm").value, 1e-3);  // millimetre
  expect_relative(parse_unit("ms").value, 1e-3);  // millisecond
  expect_relative(parse_unit("h").value, 3600);   // hour, not hecto
  expect_relative(parse_unit("mol").value, 1);
  EXPECT_FALSE(find_unit_symbol("kmin"));  // only SI-style units take prefixes
  EXPECT_FALSE(find_unit_symbol("kkm"));   // and only one
  EXPECT_FALSE(find_unit_symbol("mpa"));   // case-sensitive
}

TEST(Units, ParseUnitRejects) {
  const UnitError joined = expect_unit_error([] { parse_unit("Nm"); }, {"unknown unit 'Nm'"});
  EXPECT_EQ(joined.column(), 0u);
  EXPECT_EQ(expect_unit_error([] { parse_unit("N*xyz"); }, {"unknown unit 'xyz'"}).column(), 2u);
  EXPECT_EQ(expect_unit_error([] { parse_unit("m^"); }, {"exponent"}).column(), 2u);
  EXPECT_EQ(expect_unit_error([] { parse_unit("m*"); }, {"unit symbol"}).column(), 2u);
  EXPECT_EQ(expect_unit_error([] { parse_unit("m s"); }, {"expected"}).column(), 2u);
  expect_unit_error([] { parse_unit("m^99999999999"); }, {"exponent"});
  expect_unit_error([] { parse_unit("GPa^999"); }, {"out of range"});
}

TEST(Units, BareNumberIsSI) {
  EXPECT_EQ(parse_value_as("5", "Pa"), 5.0);
  EXPECT_EQ(parse_value_as("2e-3", "m^3"), 2e-3);
  EXPECT_EQ(parse_value_as("-1.5", "m/s"), -1.5);
  EXPECT_EQ(parse_value_as("2*3", "N"), 6.0);
  EXPECT_EQ(parse_quantity("2e-3").value, 2e-3);
  EXPECT_TRUE(parse_quantity("2e-3").dimension.dimensionless());
}

TEST(Units, AcceptsExpressionsWithoutReferences) {
  expect_relative(parse_value_as("2*30 mm", "m"), 0.06);
  expect_relative(parse_value_as("-1.5 m/s", "m/s"), -1.5);
  expect_relative(parse_value_as("(1 bar + 0.5 bar)/2", "Pa"), 75000);
  expect_relative(parse_value_as("90 deg", "rad"), std::numbers::pi / 2);
  expect_relative(parse_value_as("0.5", "%"), 0.5);
}

TEST(Units, RejectsWrongDimensionNamingBothSides) {
  const UnitError error = expect_unit_error([] { parse_value_as("5 m", "Pa"); },
                                            {"'5 m' has dimension m but Pa was expected"});
  EXPECT_EQ(error.column(), 0u);
  expect_unit_error([] { parse_value_as("12 L/min", "bar"); },
                    {"'12 L/min' has dimension m^3/s but bar (Pa) was expected"});
  // Dimensionless units are still units: "90 deg" is not a pressure.
  expect_unit_error([] { parse_value_as("90 deg", "Pa"); }, {"'90 deg' has dimension 1"});
  expect_unit_error([] { parse_value_as("2 min", "m"); }, {"has dimension s but m was expected"});
}

TEST(Units, RejectsUnknownUnitWithColumn) {
  const UnitError error =
      expect_unit_error([] { parse_value_as("5 xyz", "m"); }, {"unknown unit 'xyz'"});
  EXPECT_EQ(error.column(), 2u);
  EXPECT_EQ(expect_unit_error([] { parse_quantity("5 Nm"); }, {"unknown unit 'Nm'"}).column(), 2u);
  expect_unit_error([] { parse_value_as("5", "furlong"); }, {"unknown unit 'furlong'"});
}

TEST(Units, RejectsMalformedNumbers) {
  EXPECT_EQ(expect_unit_error([] { parse_value_as("1.2.3 m", "m"); }, {"malformed number '1.2.3'"})
                .column(),
            0u);
  expect_unit_error([] { parse_value_as("abc", "m"); }, {"unknown unit 'abc'"});
  expect_unit_error([] { parse_value_as("", "m"); }, {"empty"});
  expect_unit_error([] { parse_value_as("   ", "m"); }, {"empty"});
  EXPECT_EQ(expect_unit_error([] { parse_value_as("5 MPa extra", "Pa"); }, {"'extra'"}).column(),
            6u);
  EXPECT_EQ(expect_unit_error([] { parse_value_as("3 m^", "m^3"); }, {"expected"}).column(), 4u);
  expect_unit_error([] { parse_value_as("1e999", "m"); }, {"out of range"});
  expect_unit_error([] { parse_value_as("$x", "m"); }, {"unknown parameter '$x'"});
}

}  // namespace
}  // namespace hpsim
