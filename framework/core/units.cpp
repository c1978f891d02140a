#include "framework/core/units.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

#include "framework/core/expression.hpp"

namespace hpsim {
namespace {

// Exponents are combined in long long so that the range check itself cannot overflow.
int checked_exponent(long long exponent) {
  if (exponent > Dimension::kMaxExponent || exponent < -Dimension::kMaxExponent) {
    throw UnitError("dimension exponent out of range", 0);
  }
  return static_cast<int>(exponent);
}

constexpr Dimension make_dimension(int kg, int m, int s, int kelvin = 0, int ampere = 0,
                                   int mole = 0) {
  return Dimension{{kg, m, s, kelvin, ampere, mole}};
}

struct UnitSymbol {
  std::string_view symbol;
  double scale;
  Dimension dimension;
  bool accepts_prefix;
};

constexpr double kPi = std::numbers::pi;
constexpr Dimension kPressure = make_dimension(1, -1, -2);

constexpr UnitSymbol kSymbols[] = {
    {"m", 1.0, make_dimension(0, 1, 0), true},
    {"g", 1e-3, make_dimension(1, 0, 0), true},
    {"s", 1.0, make_dimension(0, 0, 1), true},
    {"N", 1.0, make_dimension(1, 1, -2), true},
    {"Pa", 1.0, kPressure, true},
    {"J", 1.0, make_dimension(1, 2, -2), true},
    {"W", 1.0, make_dimension(1, 2, -3), true},
    {"L", 1e-3, make_dimension(0, 3, 0), true},
    {"l", 1e-3, make_dimension(0, 3, 0), true},
    {"Hz", 1.0, make_dimension(0, 0, -1), true},
    {"K", 1.0, make_dimension(0, 0, 0, 1), true},
    {"A", 1.0, make_dimension(0, 0, 0, 0, 1), true},
    {"mol", 1.0, make_dimension(0, 0, 0, 0, 0, 1), true},
    {"rad", 1.0, Dimension{}, true},
    {"bar", 1e5, kPressure, true},
    {"St", 1e-4, make_dimension(0, 2, -1), true},
    {"deg", kPi / 180.0, Dimension{}, false},
    {"rev", 2.0 * kPi, Dimension{}, false},
    {"rpm", 2.0 * kPi / 60.0, make_dimension(0, 0, -1), false},
    {"min", 60.0, make_dimension(0, 0, 1), false},
    {"h", 3600.0, make_dimension(0, 0, 1), false},
    {"percent", 0.01, Dimension{}, false},
    {"%", 0.01, Dimension{}, false},
};

struct Prefix {
  std::string_view text;
  double scale;
};

// "da" comes first so it is not read as an (unsupported) "d" prefix.
constexpr Prefix kPrefixes[] = {
    {"da", 1e1}, {"G", 1e9},  {"M", 1e6},         {"k", 1e3},         {"h", 1e2},  {"c", 1e-2},
    {"m", 1e-3}, {"u", 1e-6}, {"\xC2\xB5", 1e-6}, {"\xCE\xBC", 1e-6}, {"n", 1e-9},
};

const UnitSymbol* find_exact(std::string_view symbol) {
  for (const UnitSymbol& entry : kSymbols) {
    if (entry.symbol == symbol) return &entry;
  }
  return nullptr;
}

// Unit symbols are letters, '%' and non-ASCII bytes (for µ); digits end a symbol.
bool is_symbol_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '%' ||
         static_cast<unsigned char>(c) >= 0x80;
}

// Left-to-right parser for the restricted unit grammar of parse_unit.
class UnitParser {
 public:
  explicit UnitParser(std::string_view text) : text_(text) {}

  Quantity parse() {
    skip_spaces();
    if (position_ == text_.size()) return Quantity{1.0, {}};
    Quantity result = factor();
    while (true) {
      skip_spaces();
      if (position_ == text_.size()) return result;
      const char op = text_[position_];
      const std::size_t column = position_;
      if (op != '*' && op != '/') fail("expected '*', '/' or '^' in unit", column);
      ++position_;
      const Quantity next = factor();
      result.value = op == '*' ? result.value * next.value : result.value / next.value;
      result.dimension = with_column(column, [&] {
        return op == '*' ? result.dimension * next.dimension : result.dimension / next.dimension;
      });
    }
  }

 private:
  [[noreturn]] static void fail(const std::string& message, std::size_t column) {
    throw UnitError(message, column);
  }

  // Dimension arithmetic reports column 0; point at the operator instead.
  template <typename Operation>
  static Dimension with_column(std::size_t column, Operation operation) {
    try {
      return operation();
    } catch (const UnitError& error) {
      fail(error.what(), column);
    }
  }

  void skip_spaces() {
    while (position_ < text_.size() && (text_[position_] == ' ' || text_[position_] == '\t')) {
      ++position_;
    }
  }

  // symbol ["^" integer], or the number 1 (as in "1/s").
  Quantity factor() {
    skip_spaces();
    const std::size_t start = position_;
    if (position_ < text_.size() && text_[position_] == '1') {
      ++position_;
      return Quantity{1.0, {}};
    }
    while (position_ < text_.size() && is_symbol_char(text_[position_])) ++position_;
    const std::string_view symbol = text_.substr(start, position_ - start);
    if (symbol.empty()) {
      fail(start == text_.size() ? "unit ends where a unit symbol was expected"
                                 : "expected a unit symbol",
           start);
    }
    const std::optional<Quantity> unit = find_unit_symbol(symbol);
    if (!unit) fail("unknown unit '" + std::string(symbol) + "'", start);
    skip_spaces();
    if (position_ == text_.size() || text_[position_] != '^') return *unit;
    ++position_;
    skip_spaces();
    const std::size_t exponent_column = position_;
    int power = 0;
    const char* begin = text_.data() + position_;
    const char* end = text_.data() + text_.size();
    if (begin != end && *begin == '+') ++begin;  // from_chars accepts only '-'
    const auto [stop, error] = std::from_chars(begin, end, power);
    if (error != std::errc{} || std::abs(power) > Dimension::kMaxExponent) {
      fail("expected an integer exponent after '^'", exponent_column);
    }
    position_ = static_cast<std::size_t>(stop - text_.data());
    const double scale = std::pow(unit->value, power);
    if (!std::isfinite(scale) || scale == 0.0) fail("unit scale out of range", start);
    return Quantity{scale, with_column(start, [&] { return unit->dimension.pow(power); })};
  }

  std::string_view text_;
  std::size_t position_ = 0;
};

}  // namespace

Dimension Dimension::operator*(const Dimension& other) const {
  Dimension result;
  for (int i = 0; i < kCount; ++i) {
    result.exponent[i] = checked_exponent(static_cast<long long>(exponent[i]) + other.exponent[i]);
  }
  return result;
}

Dimension Dimension::operator/(const Dimension& other) const {
  Dimension result;
  for (int i = 0; i < kCount; ++i) {
    result.exponent[i] = checked_exponent(static_cast<long long>(exponent[i]) - other.exponent[i]);
  }
  return result;
}

Dimension Dimension::pow(int power) const {
  Dimension result;
  for (int i = 0; i < kCount; ++i) {
    result.exponent[i] = checked_exponent(static_cast<long long>(exponent[i]) * power);
  }
  return result;
}

std::string Dimension::to_string() const {
  static constexpr std::string_view kNames[kCount] = {"kg", "m", "s", "K", "A", "mol"};
  std::string text;
  for (int i = 0; i < kCount; ++i) {
    if (exponent[i] == 0) continue;
    if (!text.empty()) text += '*';
    text += kNames[i];
    if (exponent[i] != 1) text += '^' + std::to_string(exponent[i]);
  }
  return text.empty() ? "1" : text;
}

std::string Dimension::name() const {
  // Checked in order: the first whose dimension matches names it (so "N*m" and not "J" for
  // a torque would need the quantity, which a dimension does not know: energy comes first).
  static constexpr std::string_view kCommonUnits[] = {
      "Pa",      "N",  "m^3/s", "m^3",      "m^2",    "m/s",     "m/s^2", "N*s/m",
      "N/m",     "J",  "W",     "kg",       "kg*m^2", "kg/m^3",  "Pa*s",  "m^3/Pa",
      "rad/s^2", "Hz", "N*m*s", "Pa*s/m^3", "kg/s",   "m^3/s/Pa"};
  for (std::string_view unit : kCommonUnits) {
    if (parse_unit(unit).dimension == *this) return std::string(unit);
  }
  return to_string();
}

std::optional<Quantity> find_unit_symbol(std::string_view symbol) {
  if (const UnitSymbol* exact = find_exact(symbol)) {
    return Quantity{exact->scale, exact->dimension};
  }
  for (const Prefix& prefix : kPrefixes) {
    if (!symbol.starts_with(prefix.text)) continue;
    const UnitSymbol* base = find_exact(symbol.substr(prefix.text.size()));
    if (base != nullptr && base->accepts_prefix) {
      return Quantity{prefix.scale * base->scale, base->dimension};
    }
  }
  return std::nullopt;
}

Quantity parse_unit(std::string_view unit_text) { return UnitParser(unit_text).parse(); }

std::string si_unit(std::string_view unit) {
  const Quantity parsed = parse_unit(unit);
  if (parsed.value == 1.0 && !unit.empty()) return std::string(unit);
  return parsed.dimension.name();
}

namespace {

// Values are expressions without references; report their errors as unit errors.
EvaluatedExpression evaluate_value(std::string_view text) {
  try {
    return evaluate_expression_detailed(text, ParameterResolver{});
  } catch (const ExpressionError& error) {
    throw UnitError(error.what(), error.column());
  }
}

std::string_view trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

}  // namespace

Quantity parse_quantity(std::string_view text) { return evaluate_value(text).quantity; }

std::string expected_unit_text(std::string_view unit, const Dimension& dimension) {
  const std::string written(trimmed(unit).empty() ? "1" : trimmed(unit));
  const std::string named = dimension.name();
  return named == written ? written : written + " (" + named + ")";
}

double parse_value_as(std::string_view text, std::string_view expected_unit) {
  const Quantity expected = parse_unit(expected_unit);
  const EvaluatedExpression given = evaluate_value(text);
  if (given.plain_number || given.quantity.dimension == expected.dimension) {
    return given.quantity.value;
  }
  throw UnitError("'" + std::string(trimmed(text)) + "' has dimension " +
                      given.quantity.dimension.name() + " but " +
                      expected_unit_text(expected_unit, expected.dimension) + " was expected",
                  0);
}

}  // namespace hpsim
