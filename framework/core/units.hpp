// Physical units at the netlist boundary.
//
// Inside hpsim every quantity is SI. Values in a netlist carry a unit ("5.3 MPa",
// "12 L/min", "1 L/min/bar"); they are converted to SI once, at load time, and their
// dimension is checked against the parameter's declared unit.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hpsim {

// Exponents of the SI base dimensions that hpsim uses. Angles are dimensionless
// (rad = 1), as in SI; "deg" is a scale factor, not a dimension.
struct Dimension {
  enum Base { kMass, kLength, kTime, kTemperature, kCurrent, kAmount, kCount };
  std::array<int, kCount> exponent{};

  bool operator==(const Dimension&) const = default;
  // These throw UnitError (column 0) if an exponent would leave
  // [-kMaxExponent, kMaxExponent]; that only happens for absurd input, and checking
  // keeps the int arithmetic free of overflow.
  static constexpr int kMaxExponent = 1000;
  Dimension operator*(const Dimension& other) const;
  Dimension operator/(const Dimension& other) const;
  Dimension pow(int power) const;
  bool dimensionless() const { return *this == Dimension{}; }
  // Base symbols in the order kg, m, s, K, A, mol, joined by '*', each with "^n"
  // unless n is 1 and negative exponents written out: "kg*m^-1*s^-2" (pascal),
  // "m^3*s^-1". "1" when dimensionless.
  std::string to_string() const;
  // As people write it: the SI unit of a common quantity ("Pa", "N", "m^3/s", "N*s/m",
  // "m/s^2", ...), or to_string() when none is. What error messages show.
  std::string name() const;
};

// A value in SI with its dimension.
struct Quantity {
  double value = 0.0;
  Dimension dimension;
};

// Thrown for an unknown unit, a malformed unit expression or a dimension mismatch.
// `column` is the 0-based offset in the parsed text where the problem starts.
class UnitError : public std::runtime_error {
 public:
  UnitError(const std::string& message, std::size_t column)
      : std::runtime_error(message), column_(column) {}
  std::size_t column() const { return column_; }

 private:
  std::size_t column_;
};

// Looks up one unit symbol, optionally prefixed: "m", "kg", "MPa", "min", "cSt", "µm".
// An exact symbol wins over a prefix reading ("min" is minutes, "mm" millimetres).
// Symbols are case-sensitive. Returns std::nullopt for an unknown symbol.
//   Prefixable: m g s N Pa J W L l Hz K A mol rad bar St
//   Prefixes:   G M k h da c m u n, and µ (U+00B5 or U+03BC, UTF-8)
//   Fixed:      min h deg rev rpm percent %
std::optional<Quantity> find_unit_symbol(std::string_view symbol);

// Parses a unit expression such as "MPa", "L/min/bar", "N*s/m", "cm^3", "m/s^2",
// "kg*m^2", "1/s", "rad/s" into the SI scale factor and dimension: symbols (see
// find_unit_symbol) joined left to right by '*' and '/', each with an optional
// integer power "^n" ("s^-2"). "1" and "" mean dimensionless. "Nm" is unknown: write
// "N*m". Throws UnitError "unknown unit 'xyz'" or a syntax message, with the column.
Quantity parse_unit(std::string_view unit_text);

// The SI unit that a value given in `unit` is kept in: `unit` itself when it is coherent SI
// (a scale of 1: "N*m", "m/s", "rad"), else its dimension's name ("mm" is kept in m, "bar"
// in Pa, "deg" in 1). Throws UnitError as parse_unit does.
std::string si_unit(std::string_view unit);

// Parses "<number> [unit]" ("5.3 MPa", "70 bar", "2e-3", "-1.5 m/s") into SI. Any
// expression without `$` references is accepted ("2*30 mm"); see expression.hpp.
// ExpressionErrors are rethrown as UnitError with the same message and column.
Quantity parse_quantity(std::string_view text);

// Converts `text` (as parse_quantity) to SI and checks it has the dimension of
// `expected_unit`. A plain number, with no unit symbol at all ("5", "2*3"), is taken
// as already SI. On mismatch throws UnitError, column 0, naming both sides:
//   "'5 m' has dimension m but Pa was expected", "... but bar (Pa) was expected"
double parse_value_as(std::string_view text, std::string_view expected_unit);

// "bar (Pa)", or just "Pa" when the unit is its dimension's own name: how an error names
// the unit it expected.
std::string expected_unit_text(std::string_view unit, const Dimension& dimension);

}  // namespace hpsim
