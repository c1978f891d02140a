// Arithmetic on quantities with units, for parameter values in netlists.
//
//   "2*$area"  "0.5 * $d^2"  "sqrt(4*$A/pi)"  "6000 N*s/m"  "($p0 + 2 bar) / 2"
//
// A number followed by a unit symbol binds tighter than * and /, so "2 m / 4 s" is
// 0.5 m/s and "6000 N*s/m" reads as written. `$name` looks a parameter up through
// the resolver. Bare identifiers are functions (sqrt, abs, exp, log, sin, cos, tan,
// atan, tanh, min, max, pow), constants (pi, g_n), or unit symbols ("1/s").
// Addition and subtraction need equal dimensions; ^ needs a dimensionless, integer
// exponent unless its base is dimensionless.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "framework/core/units.hpp"

namespace hpsim {

// Returns the value of `$name`, or std::nullopt if no such parameter exists.
using ParameterResolver = std::function<std::optional<Quantity>(std::string_view name)>;

// Thrown on a syntax error, an unknown name, or a dimension error in an expression.
// `column` is the 0-based offset in the expression text.
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(const std::string& message, std::size_t column)
      : std::runtime_error(message), column_(column) {}
  std::size_t column() const { return column_; }

 private:
  std::size_t column_;
};

// Evaluates `text` to SI. An empty resolver knows no parameters. Grammar, loosest
// binding first: + - (binary), * /, unary + -, ^ (right-associative, so -2^2 is -4
// and 2^-1 is 0.5), then operands: numbers ("1e-3", ".5"), a number with its unit
// ("50 cm^3", "12 L/min" is (12 L)/min), $name (name: [A-Za-z_][A-Za-z0-9_.]*),
// f(args), constants, unit symbols, ( ... ). Nesting deeper than 200 levels, a division
// by zero and any other non-finite intermediate value are errors, the last named by the
// operation that made it ("1e308 GPa overflows: it is about 1e+317 kg*m^-1*s^-2 in SI
// units, ...", "sqrt(-1) is not a number (NaN)"). Throws only ExpressionError, or
// whatever `resolve` itself throws.
Quantity evaluate_expression(std::string_view text, const ParameterResolver& resolve);

// The value of an expression and whether it was built from plain numbers only: no
// unit symbol, no $reference and no dimensioned constant (g_n). A caller may then
// read a bare "5" or "2*3" in its own declared unit.
struct EvaluatedExpression {
  Quantity quantity;
  bool plain_number = true;
};
EvaluatedExpression evaluate_expression_detailed(std::string_view text,
                                                 const ParameterResolver& resolve);

// True if `text` refers to any `$name` (used to decide evaluation order and to show
// expressions in diagnostics).
bool expression_has_references(std::string_view text);

// An expression over a model's items, compiled once and evaluated at every output time:
// an output's `value:` ("1000 * (body.z - wheel.z)", "damper.p_rebound - 1 atm"). The
// grammar is evaluate_expression's with one more operand: a dotted name ("body.z",
// "front.damper.p_rebound") is an item. Unit symbols, functions and constants never hold
// a dot, so a dotted name means nothing else. What holds no item is evaluated, and
// checked, as evaluate_expression does; dimensions are checked throughout, and the
// exponent of a dimensioned base must hold no item. Evaluation is plain IEEE arithmetic:
// a division by zero gives an infinity and sqrt of a negative value NaN, recorded as they
// are instead of stopping a run.
class ItemExpression {
 public:
  // The SI dimension of item `name`, found at `column` (0-based) of the text. Asked once
  // per distinct item, in order of first appearance; throws (the caller's located error)
  // for a name that is not an item.
  using ItemResolver = std::function<Dimension(std::string_view name, std::size_t column)>;

  // Throws ExpressionError (with the column) or whatever the resolvers throw.
  ItemExpression(std::string_view text, const ParameterResolver& parameters,
                 const ItemResolver& items);

  const Dimension& dimension() const { return dimension_; }
  // The distinct items, in order of first appearance: the order of the values below.
  const std::vector<std::string>& items() const { return items_; }
  // The value (SI) at the items' values (SI).
  double evaluate(const std::vector<double>& item_values) const;
  // d value / d item, for each item, at the items' values: exact (dual numbers).
  std::vector<double> gradient(const std::vector<double>& item_values) const;

  // One operation; its operands come before it in nodes_.
  struct Node {
    enum class Op {
      kConstant,
      kItem,
      kAdd,
      kSubtract,
      kMultiply,
      kDivide,
      kNegate,
      kPower,
      kMin,
      kMax,
      kAbs,
      kSqrt,
      kExp,
      kLog,
      kSin,
      kCos,
      kTan,
      kAtan,
      kTanh
    };
    Op op = Op::kConstant;
    int a = -1, b = -1;  // operand nodes; for kItem, `a` is the item's index
    double constant = 0.0;
  };

 private:
  template <class S>
  S evaluate_as(const S* item_values) const;

  Dimension dimension_;
  std::vector<std::string> items_;
  std::vector<Node> nodes_;  // the last one is the expression's value
};

}  // namespace hpsim
