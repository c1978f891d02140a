// Fuzz target: the expression evaluator, with two parameters to refer to ($a in Pa, $b
// dimensionless). A user error is an ExpressionError or UnitError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/core/expression.hpp"
#include "framework/core/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const hpsim::ParameterResolver resolve =
      [](std::string_view name) -> std::optional<hpsim::Quantity> {
    if (name == "a") return hpsim::parse_quantity("7 MPa");
    if (name == "b") return hpsim::parse_quantity("0.5");
    return std::nullopt;
  };
  try {
    hpsim::evaluate_expression(text, resolve);
  } catch (const hpsim::ExpressionError&) {
  } catch (const hpsim::UnitError&) {
  }
  return 0;
}
