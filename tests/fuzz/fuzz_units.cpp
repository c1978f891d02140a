// Fuzz target: the unit parser and quantity parser. A user error is a UnitError; any other
// exception, crash, leak or undefined behaviour is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/core/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hpsim::parse_unit(text);
  } catch (const hpsim::UnitError&) {
  }
  try {
    hpsim::parse_quantity(text);
  } catch (const hpsim::UnitError&) {
  }
  try {
    hpsim::parse_value_as(text, "N*s/m");
  } catch (const hpsim::UnitError&) {
  }
  return 0;
}
