#include "framework/core/expression.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace hpsim {
namespace {

constexpr int kMaxNesting = 200;

bool is_name_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_char(char c) { return is_name_start(c) || is_digit(c) || c == '.'; }
// Bare identifiers may also hold non-ASCII bytes, so that "µm" reaches the unit table.
bool is_word_char(char c) { return is_name_char(c) || static_cast<unsigned char>(c) >= 0x80; }

[[noreturn]] void fail(const std::string& message, std::size_t column) {
  throw ExpressionError(message, column);
}

enum class TokenKind { kNumber, kIdentifier, kReference, kSymbol, kEnd };

struct Token {
  TokenKind kind;
  std::string_view text;  // a reference's name, without the '$'
  std::size_t column;
  double number = 0.0;

  bool is(char symbol) const { return kind == TokenKind::kSymbol && text[0] == symbol; }
  std::string shown() const {
    std::string shown_text = kind == TokenKind::kReference ? "$" : "";
    shown_text.append(text);
    return shown_text;
  }
};

std::string printable(char c) {
  if (c >= ' ' && c <= '~') return std::string(1, c);
  static constexpr char kHex[] = "0123456789abcdef";
  const auto byte = static_cast<unsigned char>(c);
  return std::string("\\x") + kHex[byte >> 4] + kHex[byte & 0xF];
}

std::string format_number(double value) {  // shortest text that reads back exactly
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

Token number_token(std::string_view text, std::size_t start, std::size_t& i) {
  // Take every digit and dot, so that "1.2.3" is reported whole, not as two numbers.
  while (i < text.size() && (is_digit(text[i]) || text[i] == '.')) ++i;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    std::size_t after = i + 1;
    if (after < text.size() && (text[after] == '+' || text[after] == '-')) ++after;
    if (after < text.size() && is_digit(text[after])) {  // else the 'e' starts a word
      for (i = after; i < text.size() && is_digit(text[i]);) ++i;
    }
  }
  const std::string_view literal = text.substr(start, i - start);
  double value = 0.0;
  const auto [stop, error] =
      std::from_chars(literal.data(), literal.data() + literal.size(), value);
  if (error == std::errc::result_out_of_range) {
    fail("number out of range '" + std::string(literal) + "'", start);
  }
  if (error != std::errc{} || stop != literal.data() + literal.size()) {
    fail("malformed number '" + std::string(literal) + "'", start);
  }
  return {TokenKind::kNumber, literal, start, value};
}

std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const std::size_t start = i;
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      ++i;
    } else if (is_digit(c) || c == '.') {
      tokens.push_back(number_token(text, start, i));
    } else if (c == '$') {
      if (++i == text.size() || !is_name_start(text[i])) {
        fail("expected a parameter name after '$'", start);
      }
      while (i < text.size() && is_name_char(text[i])) ++i;
      tokens.push_back({TokenKind::kReference, text.substr(start + 1, i - start - 1), start});
    } else if (is_word_char(c) || c == '%') {
      if (c == '%') ++i;
      while (i < text.size() && c != '%' && is_word_char(text[i])) ++i;
      tokens.push_back({TokenKind::kIdentifier, text.substr(start, i - start), start});
    } else if (std::string_view("+-*/^(),").find(c) != std::string_view::npos) {
      tokens.push_back({TokenKind::kSymbol, text.substr(i++, 1), start});
    } else {
      fail("unexpected character '" + printable(c) + "'", start);
    }
  }
  tokens.push_back({TokenKind::kEnd, {}, text.size()});
  return tokens;
}

bool is_constant(std::string_view name) { return name == "pi" || name == "g_n"; }
bool is_binary_function(std::string_view name) {
  return name == "min" || name == "max" || name == "pow";
}

// Lambdas, because the standard library's functions may not have their address taken.
struct DimensionlessFunction {
  std::string_view name;
  double (*kernel)(double);
};
constexpr DimensionlessFunction kDimensionlessFunctions[] = {
    {"exp", [](double x) { return std::exp(x); }},
    {"log", [](double x) { return std::log(x); }},
    {"sin", [](double x) { return std::sin(x); }},
    {"cos", [](double x) { return std::cos(x); }},
    {"tan", [](double x) { return std::tan(x); }},
    {"atan", [](double x) { return std::atan(x); }},
    {"tanh", [](double x) { return std::tanh(x); }},
};

bool is_function(std::string_view name) {
  if (name == "sqrt" || name == "abs" || is_binary_function(name)) return true;
  for (const DimensionlessFunction& function : kDimensionlessFunctions) {
    if (function.name == name) return true;
  }
  return false;
}

std::string shown_quantity(const Quantity& quantity) {
  const std::string value = format_number(quantity.value);
  return quantity.dimension.dimensionless() ? value : value + " " + quantity.dimension.to_string();
}

// "1.5e+317": ten to the power `log10_value`, which is past what a double holds.
std::string power_of_ten(double log10_value) {
  double exponent = std::floor(log10_value);
  char buffer[32];
  const double mantissa = std::pow(10.0, log10_value - exponent);
  std::string digits(
      buffer,
      std::to_chars(buffer, buffer + sizeof buffer, mantissa, std::chars_format::general, 3).ptr);
  if (digits == "10") {  // rounded up to the next power
    digits = "1";
    exponent += 1.0;
  }
  return digits + "e" + (exponent < 0 ? "-" : "+") + format_number(std::fabs(exponent));
}

// What made a value that is not finite, for its message.
struct Operation {
  std::string text;  // as written or in SI: "1e308 GPa", "sqrt(-1)", "1e+200 * 1e+200"
  // log10 of the magnitude the exact result has, where an overflow leaves it known.
  double log10_magnitude = std::numeric_limits<double>::quiet_NaN();
};

// Values stay finite: the first operation whose result is not ends the evaluation, named
// with what it would have been.
template <typename Describe>
Quantity finite(Quantity quantity, std::size_t column, Describe describe) {
  if (std::isfinite(quantity.value)) return quantity;
  const Operation operation = describe();
  if (std::isnan(quantity.value)) fail(operation.text + " is not a number (NaN)", column);
  if (!std::isfinite(operation.log10_magnitude)) {
    fail(operation.text + " is not finite (" + (quantity.value > 0 ? "+" : "-") + "inf)", column);
  }
  const std::string unit =
      quantity.dimension.dimensionless() ? "" : " " + quantity.dimension.to_string();
  fail(operation.text + " overflows: it is about " + power_of_ten(operation.log10_magnitude) +
           unit + " in SI units, beyond the largest finite number (" +
           power_of_ten(std::log10(std::numeric_limits<double>::max())) + ")",
       column);
}

double log10_of_product(double a, double b) {
  return std::log10(std::fabs(a)) + std::log10(std::fabs(b));
}

// Dimension arithmetic reports exponent overflow at column 0; point at the operator.
template <typename Operation>
Dimension dimension_at(std::size_t column, Operation operation) {
  try {
    return operation();
  } catch (const UnitError& error) {
    fail(error.what(), column);
  }
}

Quantity raise(const Quantity& base, const Quantity& exponent, std::size_t column) {
  if (!exponent.dimension.dimensionless()) {
    fail("exponent must be dimensionless, not " + exponent.dimension.to_string(), column);
  }
  const auto describe = [&] {
    const bool bare = base.dimension.dimensionless() && base.value >= 0;
    return Operation{(bare ? shown_quantity(base) : "(" + shown_quantity(base) + ")") + "^" +
                         format_number(exponent.value),
                     exponent.value * std::log10(std::fabs(base.value))};
  };
  if (base.dimension.dimensionless()) {
    return finite({std::pow(base.value, exponent.value), {}}, column, describe);
  }
  // Only integer powers of a dimensioned quantity have a dimension we can represent.
  if (exponent.value != std::round(exponent.value) ||
      std::abs(exponent.value) > Dimension::kMaxExponent) {
    fail("exponent of a quantity with dimension " + base.dimension.to_string() +
             " must be an integer, not " + format_number(exponent.value),
         column);
  }
  const int power = static_cast<int>(exponent.value);
  return finite({std::pow(base.value, power),
                 dimension_at(column, [&] { return base.dimension.pow(power); })},
                column, describe);
}

Quantity apply(const std::string& function, const std::vector<Quantity>& args, std::size_t column) {
  const std::size_t arity = is_binary_function(function) ? 2 : 1;
  if (args.size() != arity) {
    fail("function '" + function + "' takes " + std::to_string(arity) +
             (arity == 1 ? " argument, not " : " arguments, not ") + std::to_string(args.size()),
         column);
  }
  const Quantity& x = args[0];
  if (function == "pow") return raise(x, args[1], column);
  if (function == "min" || function == "max") {
    if (x.dimension != args[1].dimension) {
      fail("arguments of '" + function + "' have different dimensions " + x.dimension.to_string() +
               " and " + args[1].dimension.to_string(),
           column);
    }
    const bool first = function == "min" ? x.value <= args[1].value : x.value >= args[1].value;
    return first ? x : args[1];
  }
  if (function == "abs") return {std::abs(x.value), x.dimension};
  if (function == "sqrt") {
    Dimension root;
    for (int i = 0; i < Dimension::kCount; ++i) {
      if (x.dimension.exponent[i] % 2 != 0) {
        fail("sqrt of " + x.dimension.to_string() + " has no whole-number dimension", column);
      }
      root.exponent[i] = x.dimension.exponent[i] / 2;
    }
    return {std::sqrt(x.value), root};
  }
  if (!x.dimension.dimensionless()) {
    fail("function '" + function + "' needs a dimensionless argument, not " +
             x.dimension.to_string(),
         column);
  }
  for (const auto& [name, kernel] : kDimensionlessFunctions) {
    if (name == function) return {kernel(x.value), {}};
  }
  fail("unknown function '" + function + "'", column);  // unreachable: checked by the caller
}

// Recursive descent that evaluates as it parses; there is no syntax tree. Any error
// ends the whole evaluation, so state such as nesting_ needs no unwinding.
class Parser {
 public:
  Parser(std::string_view text, const ParameterResolver& resolve)
      : text_(text), tokens_(tokenize(text)), resolve_(resolve) {}

  EvaluatedExpression parse() {
    if (peek().kind == TokenKind::kEnd) fail("empty expression", 0);
    const Quantity result = expression();
    if (const Token& rest = peek(); rest.kind != TokenKind::kEnd) {
      fail(rest.is(')') ? "unexpected ')'" : "missing operator before '" + rest.shown() + "'",
           rest.column);
    }
    return {result, plain_number_};
  }

 private:
  const Token& peek(std::size_t ahead = 0) const {
    return tokens_[std::min(position_ + ahead, tokens_.size() - 1)];
  }
  const Token& advance() {
    const Token& token = peek();
    if (position_ + 1 < tokens_.size()) ++position_;
    return token;
  }

  // expression := term { ("+" | "-") term }
  Quantity expression() {
    Quantity result = term();
    while (peek().is('+') || peek().is('-')) {
      const Token& op = advance();
      const bool add = op.is('+');
      const Quantity right = term();
      if (right.dimension != result.dimension) {
        fail(std::string(add ? "cannot add " : "cannot subtract ") + right.dimension.to_string() +
                 (add ? " to " : " from ") + result.dimension.to_string(),
             op.column);
      }
      const double sum = add ? result.value + right.value : result.value - right.value;
      result = finite({sum, result.dimension}, op.column, [&] {
        // Halved, the sum is finite again.
        const double half =
            add ? result.value / 2 + right.value / 2 : result.value / 2 - right.value / 2;
        return Operation{shown_quantity(result) + (add ? " + " : " - ") + shown_quantity(right),
                         std::log10(std::fabs(half)) + std::log10(2.0)};
      });
    }
    return result;
  }

  // term := unary { ("*" | "/") unary }
  Quantity term() {
    Quantity result = unary();
    while (peek().is('*') || peek().is('/')) {
      const Token& op = advance();
      const bool multiply = op.is('*');
      const Quantity right = unary();
      const Dimension dimension = dimension_at(op.column, [&] {
        return multiply ? result.dimension * right.dimension : result.dimension / right.dimension;
      });
      if (!multiply && right.value == 0.0) {
        fail("division by zero: " + shown_quantity(result) + " / " + shown_quantity(right),
             op.column);
      }
      const double product = multiply ? result.value * right.value : result.value / right.value;
      result = finite({product, dimension}, op.column, [&] {
        return Operation{
            shown_quantity(result) + (multiply ? " * " : " / ") + shown_quantity(right),
            log10_of_product(result.value, multiply ? right.value : 1 / right.value)};
      });
    }
    return result;
  }

  // unary := ("-" | "+") unary | power. Every recursive path passes through here, so
  // this is where nesting is limited.
  Quantity unary() {
    if (++nesting_ > kMaxNesting) {
      fail("expression is nested too deeply (limit " + std::to_string(kMaxNesting) + ")",
           peek().column);
    }
    Quantity result;
    if (peek().is('-') || peek().is('+')) {
      const bool negate = advance().is('-');
      result = unary();
      if (negate) result.value = -result.value;
    } else {
      result = power();
    }
    --nesting_;
    return result;
  }

  // power := operand ["^" exponent]. The exponent is a unary, which makes ^
  // right-associative and allows "2^-1", while "-2^2" still negates the power.
  Quantity power() {
    const Quantity base = operand();
    return peek().is('^') ? raise_by_exponent(base) : base;
  }

  Quantity raise_by_exponent(const Quantity& base) {
    const std::size_t column = advance().column;
    number_is_exponent_ = true;  // "m^2 kg" is m^2 then kg, not m^(2 kg)
    return raise(base, unary(), column);
  }

  // operand := number [unit ["^" exponent]] | primary. An identifier right after a
  // number is its unit, unless it is a constant or a call ("2 pi" lacks an operator).
  Quantity operand() {
    const bool number_is_exponent = std::exchange(number_is_exponent_, false);
    if (peek().kind != TokenKind::kNumber) return primary();
    const Token& number = advance();
    const Token& next = peek();
    if (number_is_exponent || next.kind != TokenKind::kIdentifier || is_constant(next.text) ||
        peek(1).is('(')) {
      return {number.number, {}};
    }
    Quantity unit = unit_symbol(advance());
    if (peek().is('^')) unit = raise_by_exponent(unit);
    return finite({number.number * unit.value, unit.dimension}, next.column, [&] {
      return Operation{written_since(number.column), log10_of_product(number.number, unit.value)};
    });
  }

  Quantity unit_symbol(const Token& token) {
    const std::optional<Quantity> unit = find_unit_symbol(token.text);
    if (!unit) {
      fail(is_function(token.text) ? "function '" + token.shown() + "' needs '('"
                                   : "unknown unit '" + token.shown() + "'",
           token.column);
    }
    plain_number_ = false;
    return *unit;
  }

  // primary := $name | "(" expression ")" [unit] | function "(" args ")" | constant | unit
  Quantity primary() {
    const Token& token = advance();
    if (token.kind == TokenKind::kReference) {
      plain_number_ = false;
      const std::optional<Quantity> value = resolve_ ? resolve_(token.text) : std::nullopt;
      if (!value) fail("unknown parameter '" + token.shown() + "'", token.column);
      return finite(*value, token.column, [&] { return Operation{"parameter " + token.shown()}; });
    }
    if (token.kind == TokenKind::kIdentifier) {
      if (peek().is('(')) return call(token);
      if (token.text == "pi") return {std::numbers::pi, {}};
      if (token.text != "g_n") return unit_symbol(token);
      plain_number_ = false;
      return {9.80665, Dimension{{0, 1, -2}}};
    }
    if (token.is('(')) {
      const Quantity inner = expression();
      expect_closing(token.column);
      // "(1/3) s": a unit right after a parenthesis applies to it, as after a number.
      const Token& next = peek();
      if (next.kind != TokenKind::kIdentifier || is_constant(next.text) || peek(1).is('(')) {
        return inner;
      }
      Quantity unit = unit_symbol(advance());
      if (peek().is('^')) unit = raise_by_exponent(unit);
      const Dimension dimension =
          dimension_at(next.column, [&] { return inner.dimension * unit.dimension; });
      return finite({inner.value * unit.value, dimension}, next.column, [&] {
        return Operation{"(" + shown_quantity(inner) + ") " + written_since(next.column),
                         log10_of_product(inner.value, unit.value)};
      });
    }
    if (token.kind == TokenKind::kEnd)
      fail("expression ends where a value was expected", token.column);
    fail("expected a value, not '" + token.shown() + "'", token.column);
  }

  void expect_closing(std::size_t open_column) {
    if (!peek().is(')')) {
      fail("missing ')' for '(' at column " + std::to_string(open_column), peek().column);
    }
    advance();
  }

  Quantity call(const Token& name) {
    const std::string function = name.shown();
    if (!is_function(function)) {
      fail(is_constant(function) ? "'" + function + "' is not a function"
                                 : "unknown function '" + function + "'",
           name.column);
    }
    const std::size_t open_column = advance().column;
    std::vector<Quantity> args{expression()};
    while (peek().is(',')) {
      advance();
      args.push_back(expression());
    }
    expect_closing(open_column);
    return finite(apply(function, args, name.column), name.column, [&] {
      std::string text = function + "(";
      for (std::size_t i = 0; i < args.size(); ++i) {
        text += (i == 0 ? "" : ", ") + shown_quantity(args[i]);
      }
      // exp is the one function that overflows; the others give NaN or an infinity.
      return Operation{text + ")", function == "exp" ? args[0].value / std::numbers::ln10
                                                     : std::numeric_limits<double>::quiet_NaN()};
    });
  }

  // The text from column `from` to the end of the last token taken ("1e308 GPa").
  std::string written_since(std::size_t from) const {
    const Token& last = tokens_[position_ - 1];
    return std::string(text_.substr(from, last.column + last.text.size() - from));
  }

  std::string_view text_;
  std::vector<Token> tokens_;
  std::size_t position_ = 0;
  const ParameterResolver& resolve_;
  int nesting_ = 0;
  bool number_is_exponent_ = false;
  bool plain_number_ = true;
};

}  // namespace

EvaluatedExpression evaluate_expression_detailed(std::string_view text,
                                                 const ParameterResolver& resolve) {
  return Parser(text, resolve).parse();
}

Quantity evaluate_expression(std::string_view text, const ParameterResolver& resolve) {
  return evaluate_expression_detailed(text, resolve).quantity;
}

bool expression_has_references(std::string_view text) {
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    if (text[i] == '$' && is_name_start(text[i + 1])) return true;
  }
  return false;
}

}  // namespace hpsim
