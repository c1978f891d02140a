#include "framework/core/expression.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "framework/core/dual.hpp"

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

enum class TokenKind { kNumber, kIdentifier, kItem, kReference, kSymbol, kEnd };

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

// With `items`, a dotted name is an item ("body.z"); without, it is read as a unit symbol,
// which it never is.
std::vector<Token> tokenize(std::string_view text, bool items) {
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
      const std::string_view word = text.substr(start, i - start);
      const bool item = items && word.find('.') != std::string_view::npos;
      tokens.push_back({item ? TokenKind::kItem : TokenKind::kIdentifier, word, start});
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

using Op = ItemExpression::Node::Op;

// An operand or result while parsing: a known quantity, or (in an item expression) one that
// depends on items, of which only the dimension is known; `node` then builds its value.
struct Value {
  Quantity quantity;
  int node = -1;
  bool known() const { return node < 0; }
  const Dimension& dimension() const { return quantity.dimension; }
};

struct DimensionlessFunction {
  std::string_view name;
  double (*kernel)(double);  // a lambda: the standard library's may not have their address taken
  Op op;
};
constexpr DimensionlessFunction kDimensionlessFunctions[] = {
    {"exp", [](double x) { return std::exp(x); }, Op::kExp},
    {"log", [](double x) { return std::log(x); }, Op::kLog},
    {"sin", [](double x) { return std::sin(x); }, Op::kSin},
    {"cos", [](double x) { return std::cos(x); }, Op::kCos},
    {"tan", [](double x) { return std::tan(x); }, Op::kTan},
    {"atan", [](double x) { return std::atan(x); }, Op::kAtan},
    {"tanh", [](double x) { return std::tanh(x); }, Op::kTanh},
};

bool is_function(std::string_view name) {
  if (name == "sqrt" || name == "abs" || is_binary_function(name)) return true;
  for (const DimensionlessFunction& function : kDimensionlessFunctions) {
    if (function.name == name) return true;
  }
  return false;
}

// Recursive descent that evaluates what it can as it parses. Without items every value is
// known and there is no syntax tree; the items of an item expression, and what depends on
// them, become nodes of one, in an order where each node's operands come first. Any error
// ends the whole parse, so state such as nesting_ needs no unwinding.
class Parser {
 public:
  // `items` empty: dotted names are not items (a parameter's value).
  Parser(std::string_view text, const ParameterResolver& resolve,
         const ItemExpression::ItemResolver* items = nullptr,
         std::vector<ItemExpression::Node>* nodes = nullptr,
         std::vector<std::string>* item_names = nullptr)
      : text_(text),
        tokens_(tokenize(text, items != nullptr)),
        resolve_(resolve),
        items_(items),
        nodes_(nodes),
        item_names_(item_names) {}

  Value parse() {
    if (peek().kind == TokenKind::kEnd) fail("empty expression", 0);
    const Value result = expression();
    if (const Token& rest = peek(); rest.kind != TokenKind::kEnd) {
      fail(rest.is(')') ? "unexpected ')'" : "missing operator before '" + rest.shown() + "'",
           rest.column);
    }
    return result;
  }
  bool plain_number() const { return plain_number_; }
  // The node of `value`, made for a known one.
  int node_of(const Value& value) {
    if (!value.known()) return value.node;
    nodes_->push_back({Op::kConstant, -1, -1, value.quantity.value});
    return static_cast<int>(nodes_->size()) - 1;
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

  // A value that depends on items: `op` of `a` (and `b`).
  Value depending(Op op, const Dimension& dimension, const Value& a, const Value* b = nullptr) {
    const int first = node_of(a);
    const int second = b != nullptr ? node_of(*b) : -1;
    nodes_->push_back({op, first, second, 0.0});
    return {{0.0, dimension}, static_cast<int>(nodes_->size()) - 1};
  }

  // expression := term { ("+" | "-") term }
  Value expression() {
    Value result = term();
    while (peek().is('+') || peek().is('-')) {
      const Token& op = advance();
      const bool add = op.is('+');
      const Value right = term();
      if (right.dimension() != result.dimension()) {
        fail(std::string(add ? "cannot add " : "cannot subtract ") + right.dimension().name() +
                 (add ? " to " : " from ") + result.dimension().name(),
             op.column);
      }
      if (!result.known() || !right.known()) {
        result = depending(add ? Op::kAdd : Op::kSubtract, result.dimension(), result, &right);
        continue;
      }
      const Quantity& a = result.quantity;
      const Quantity& b = right.quantity;
      const double sum = add ? a.value + b.value : a.value - b.value;
      result.quantity = finite({sum, a.dimension}, op.column, [&] {
        // Halved, the sum is finite again.
        const double half = add ? a.value / 2 + b.value / 2 : a.value / 2 - b.value / 2;
        return Operation{shown_quantity(a) + (add ? " + " : " - ") + shown_quantity(b),
                         std::log10(std::fabs(half)) + std::log10(2.0)};
      });
    }
    return result;
  }

  // term := unary { ("*" | "/") unary }
  Value term() {
    Value result = unary();
    while (peek().is('*') || peek().is('/')) {
      const Token& op = advance();
      const bool multiply = op.is('*');
      const Value right = unary();
      const Dimension dimension = dimension_at(op.column, [&] {
        return multiply ? result.dimension() * right.dimension()
                        : result.dimension() / right.dimension();
      });
      if (!result.known() || !right.known()) {
        result = depending(multiply ? Op::kMultiply : Op::kDivide, dimension, result, &right);
        continue;
      }
      const Quantity& a = result.quantity;
      const Quantity& b = right.quantity;
      if (!multiply && b.value == 0.0) {
        fail("division by zero: " + shown_quantity(a) + " / " + shown_quantity(b), op.column);
      }
      const double product = multiply ? a.value * b.value : a.value / b.value;
      result.quantity = finite({product, dimension}, op.column, [&] {
        return Operation{shown_quantity(a) + (multiply ? " * " : " / ") + shown_quantity(b),
                         log10_of_product(a.value, multiply ? b.value : 1 / b.value)};
      });
    }
    return result;
  }

  // unary := ("-" | "+") unary | power. Every recursive path passes through here, so
  // this is where nesting is limited.
  Value unary() {
    if (++nesting_ > kMaxNesting) {
      fail("expression is nested too deeply (limit " + std::to_string(kMaxNesting) + ")",
           peek().column);
    }
    Value result;
    if (peek().is('-') || peek().is('+')) {
      const bool negate = advance().is('-');
      result = unary();
      if (negate && result.known()) result.quantity.value = -result.quantity.value;
      if (negate && !result.known()) result = depending(Op::kNegate, result.dimension(), result);
    } else {
      result = power();
    }
    --nesting_;
    return result;
  }

  // power := operand ["^" exponent]. The exponent is a unary, which makes ^
  // right-associative and allows "2^-1", while "-2^2" still negates the power.
  Value power() {
    const Value base = operand();
    return peek().is('^') ? raise_by_exponent(base) : base;
  }

  Value raise_by_exponent(const Value& base) {
    const std::size_t column = advance().column;
    number_is_exponent_ = true;  // "m^2 kg" is m^2 then kg, not m^(2 kg)
    return raise(base, unary(), column);
  }

  Value raise(const Value& base, const Value& exponent, std::size_t column) {
    if (!exponent.dimension().dimensionless()) {
      fail("exponent must be dimensionless, not " + exponent.dimension().name(), column);
    }
    const auto describe = [&] {
      const Quantity& b = base.quantity;
      const bool bare = b.dimension.dimensionless() && b.value >= 0;
      return Operation{(bare ? shown_quantity(b) : "(" + shown_quantity(b) + ")") + "^" +
                           format_number(exponent.quantity.value),
                       exponent.quantity.value * std::log10(std::fabs(b.value))};
    };
    if (base.dimension().dimensionless()) {
      if (!base.known() || !exponent.known()) return depending(Op::kPower, {}, base, &exponent);
      return {
          finite({std::pow(base.quantity.value, exponent.quantity.value), {}}, column, describe)};
    }
    // Only integer powers of a dimensioned quantity have a dimension we can represent.
    if (!exponent.known()) {
      fail("exponent of a quantity with dimension " + base.dimension().name() +
               " must be a number, not depend on an item",
           column);
    }
    const double exponent_value = exponent.quantity.value;
    if (exponent_value != std::round(exponent_value) ||
        std::abs(exponent_value) > Dimension::kMaxExponent) {
      fail("exponent of a quantity with dimension " + base.dimension().name() +
               " must be an integer, not " + format_number(exponent_value),
           column);
    }
    const int power = static_cast<int>(exponent_value);
    const Dimension dimension = dimension_at(column, [&] { return base.dimension().pow(power); });
    if (!base.known()) return depending(Op::kPower, dimension, base, &exponent);
    return {finite({std::pow(base.quantity.value, power), dimension}, column, describe)};
  }

  Value apply(const std::string& function, const std::vector<Value>& args, std::size_t column) {
    const std::size_t arity = is_binary_function(function) ? 2 : 1;
    if (args.size() != arity) {
      fail("function '" + function + "' takes " + std::to_string(arity) +
               (arity == 1 ? " argument, not " : " arguments, not ") + std::to_string(args.size()),
           column);
    }
    const Value& x = args[0];
    if (function == "pow") return raise(x, args[1], column);
    if (function == "min" || function == "max") {
      const Value& y = args[1];
      if (x.dimension() != y.dimension()) {
        fail("arguments of '" + function + "' have different dimensions " + x.dimension().name() +
                 " and " + y.dimension().name(),
             column);
      }
      if (!x.known() || !y.known())
        return depending(function == "min" ? Op::kMin : Op::kMax, x.dimension(), x, &y);
      const bool first = function == "min" ? x.quantity.value <= y.quantity.value
                                           : x.quantity.value >= y.quantity.value;
      return first ? x : y;
    }
    if (function == "abs") {
      if (!x.known()) return depending(Op::kAbs, x.dimension(), x);
      return {{std::abs(x.quantity.value), x.dimension()}};
    }
    if (function == "sqrt") {
      Dimension root;
      for (int i = 0; i < Dimension::kCount; ++i) {
        if (x.dimension().exponent[i] % 2 != 0) {
          fail("sqrt of " + x.dimension().name() + " has no whole-number dimension", column);
        }
        root.exponent[i] = x.dimension().exponent[i] / 2;
      }
      if (!x.known()) return depending(Op::kSqrt, root, x);
      return {{std::sqrt(x.quantity.value), root}};
    }
    if (!x.dimension().dimensionless()) {
      fail(
          "function '" + function + "' needs a dimensionless argument, not " + x.dimension().name(),
          column);
    }
    for (const DimensionlessFunction& candidate : kDimensionlessFunctions) {
      if (candidate.name != function) continue;
      if (!x.known()) return depending(candidate.op, {}, x);
      return {{candidate.kernel(x.quantity.value), {}}};
    }
    fail("unknown function '" + function + "'", column);  // unreachable: checked by the caller
  }

  // operand := number [unit ["^" exponent]] | primary. An identifier right after a
  // number is its unit, unless it is a constant or a call ("2 pi" lacks an operator).
  Value operand() {
    const bool number_is_exponent = std::exchange(number_is_exponent_, false);
    if (peek().kind != TokenKind::kNumber) return primary();
    const Token& number = advance();
    const Token& next = peek();
    if (number_is_exponent || next.kind != TokenKind::kIdentifier || is_constant(next.text) ||
        peek(1).is('(')) {
      return {{number.number, {}}};
    }
    Value unit{unit_symbol(advance())};
    if (peek().is('^')) unit = raise_by_exponent(unit);
    return {finite({number.number * unit.quantity.value, unit.dimension()}, next.column, [&] {
      return Operation{written_since(number.column),
                       log10_of_product(number.number, unit.quantity.value)};
    })};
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

  Value item(const Token& token) {
    plain_number_ = false;
    const auto known = std::find(item_names_->begin(), item_names_->end(), token.text);
    int index = static_cast<int>(known - item_names_->begin());
    Dimension dimension;
    if (known == item_names_->end()) {
      dimension = (*items_)(token.text, token.column);
      item_names_->emplace_back(token.text);
      item_dimensions_.push_back(dimension);
    } else {
      dimension = item_dimensions_[static_cast<std::size_t>(index)];
    }
    nodes_->push_back({Op::kItem, index, -1, 0.0});
    return {{0.0, dimension}, static_cast<int>(nodes_->size()) - 1};
  }

  // primary := $name | item | "(" expression ")" [unit] | function "(" args ")" | constant
  //          | unit
  Value primary() {
    const Token& token = advance();
    if (token.kind == TokenKind::kReference) {
      plain_number_ = false;
      const std::optional<Quantity> value = resolve_ ? resolve_(token.text) : std::nullopt;
      if (!value) fail("unknown parameter '" + token.shown() + "'", token.column);
      return {
          finite(*value, token.column, [&] { return Operation{"parameter " + token.shown()}; })};
    }
    if (token.kind == TokenKind::kItem) return item(token);
    if (token.kind == TokenKind::kIdentifier) {
      if (peek().is('(')) return call(token);
      if (token.text == "pi") return {{std::numbers::pi, {}}};
      if (token.text != "g_n") return {unit_symbol(token)};
      plain_number_ = false;
      return {{9.80665, Dimension{{0, 1, -2}}}};
    }
    if (token.is('(')) {
      const Value inner = expression();
      expect_closing(token.column);
      // "(1/3) s": a unit right after a parenthesis applies to it, as after a number.
      const Token& next = peek();
      if (next.kind != TokenKind::kIdentifier || is_constant(next.text) || peek(1).is('(')) {
        return inner;
      }
      Value unit{unit_symbol(advance())};
      if (peek().is('^')) unit = raise_by_exponent(unit);
      const Dimension dimension =
          dimension_at(next.column, [&] { return inner.dimension() * unit.dimension(); });
      if (!inner.known()) return depending(Op::kMultiply, dimension, inner, &unit);
      return {finite({inner.quantity.value * unit.quantity.value, dimension}, next.column, [&] {
        return Operation{"(" + shown_quantity(inner.quantity) + ") " + written_since(next.column),
                         log10_of_product(inner.quantity.value, unit.quantity.value)};
      })};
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

  Value call(const Token& name) {
    const std::string function = name.shown();
    if (!is_function(function)) {
      fail(is_constant(function) ? "'" + function + "' is not a function"
                                 : "unknown function '" + function + "'",
           name.column);
    }
    const std::size_t open_column = advance().column;
    std::vector<Value> args{expression()};
    while (peek().is(',')) {
      advance();
      args.push_back(expression());
    }
    expect_closing(open_column);
    Value result = apply(function, args, name.column);
    if (!result.known()) return result;
    result.quantity = finite(result.quantity, name.column, [&] {
      std::string text = function + "(";
      for (std::size_t i = 0; i < args.size(); ++i) {
        text += (i == 0 ? "" : ", ") + shown_quantity(args[i].quantity);
      }
      // exp is the one function that overflows; the others give NaN or an infinity.
      return Operation{text + ")", function == "exp" ? args[0].quantity.value / std::numbers::ln10
                                                     : std::numeric_limits<double>::quiet_NaN()};
    });
    return result;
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
  const ItemExpression::ItemResolver* items_;
  std::vector<ItemExpression::Node>* nodes_;
  std::vector<std::string>* item_names_;
  std::vector<Dimension> item_dimensions_;
  int nesting_ = 0;
  bool number_is_exponent_ = false;
  bool plain_number_ = true;
};

}  // namespace

EvaluatedExpression evaluate_expression_detailed(std::string_view text,
                                                 const ParameterResolver& resolve) {
  Parser parser(text, resolve);
  const Value value = parser.parse();
  return {value.quantity, parser.plain_number()};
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

ItemExpression::ItemExpression(std::string_view text, const ParameterResolver& parameters,
                               const ItemResolver& items) {
  Parser parser(text, parameters, &items, &nodes_, &items_);
  const Value value = parser.parse();
  parser.node_of(value);  // the last node: a constant when no item was named
  dimension_ = value.dimension();
}

template <class S>
S ItemExpression::evaluate_as(const S* item_values) const {
  std::vector<S> values(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& node = nodes_[i];
    S& result = values[i];
    if (node.op == Op::kConstant) {
      result = S(node.constant);
      continue;
    }
    if (node.op == Op::kItem) {
      result = item_values[node.a];
      continue;
    }
    const S& a = values[static_cast<std::size_t>(node.a)];
    const S& b = values[static_cast<std::size_t>(node.b >= 0 ? node.b : node.a)];
    switch (node.op) {
      case Op::kConstant:
      case Op::kItem:
        break;
      case Op::kAdd:
        result = a + b;
        break;
      case Op::kSubtract:
        result = a - b;
        break;
      case Op::kMultiply:
        result = a * b;
        break;
      case Op::kDivide:
        result = a / b;
        break;
      case Op::kNegate:
        result = -a;
        break;
      case Op::kPower:
        // A known exponent (always, for a dimensioned base) has no derivative to carry.
        result = nodes_[static_cast<std::size_t>(node.b)].op == Op::kConstant
                     ? pow(a, nodes_[static_cast<std::size_t>(node.b)].constant)
                     : pow(a, b);
        break;
      case Op::kMin:
        result = a <= b ? a : b;
        break;
      case Op::kMax:
        result = a >= b ? a : b;
        break;
      case Op::kAbs:
        result = abs(a);
        break;
      case Op::kSqrt:
        result = sqrt(a);
        break;
      case Op::kExp:
        result = exp(a);
        break;
      case Op::kLog:
        result = log(a);
        break;
      case Op::kSin:
        result = sin(a);
        break;
      case Op::kCos:
        result = cos(a);
        break;
      case Op::kTan:
        result = tan(a);
        break;
      case Op::kAtan:
        result = atan(a);
        break;
      case Op::kTanh:
        result = tanh(a);
        break;
    }
  }
  return values.back();
}

double ItemExpression::evaluate(const std::vector<double>& item_values) const {
  return evaluate_as(item_values.data());
}

std::vector<double> ItemExpression::gradient(const std::vector<double>& item_values) const {
  std::vector<Dual<1>> seeded(item_values.begin(), item_values.end());
  std::vector<double> slopes(item_values.size());
  for (std::size_t k = 0; k < seeded.size(); ++k) {
    seeded[k].derivative[0] = 1.0;
    slopes[k] = evaluate_as(seeded.data()).derivative[0];
    seeded[k].derivative[0] = 0.0;
  }
  return slopes;
}

}  // namespace hpsim
