// Names and values checked as text, and the pieces of text that error messages share.

#include <fmt/format.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

bool is_identifier(const std::string& name) {
  static const std::regex pattern("[A-Za-z_][A-Za-z0-9_]*");
  return std::regex_match(name, pattern);
}

std::string join(const std::vector<std::string>& items) {
  std::string joined;
  for (const auto& item : items) joined += (joined.empty() ? "" : ", ") + item;
  return joined.empty() ? "(none)" : joined;
}

bool is_plain_number(const std::string& text) {
  static const std::regex pattern(R"(\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*)");
  return std::regex_match(text, pattern);
}

std::string shown(const std::string& text) {
  constexpr std::size_t kShownCharacters = 120;
  if (text.size() <= kShownCharacters) return text;
  return fmt::format("{}... ({} characters)", text.substr(0, kShownCharacters), text.size());
}

std::string chain_text(const std::vector<std::string>& links, const std::string& separator) {
  constexpr std::size_t kShownAtEachEnd = 4;
  std::string text;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const bool hidden = i >= kShownAtEachEnd && i + kShownAtEachEnd < links.size();
    if (hidden && i == kShownAtEachEnd) {
      text += fmt::format("{}[{} more]", separator, links.size() - 2 * kShownAtEachEnd);
    }
    if (!hidden) text += (i == 0 ? "" : separator) + links[i];
  }
  return text;
}

std::string integer_problem(double value) {
  if (value != std::floor(value)) return fmt::format("{:g} is not a whole number", value);
  if (std::fabs(value) > kLargestExactInteger) {
    return fmt::format("{:g} is beyond the largest integer that is exact ({:.0f})", value,
                       kLargestExactInteger);
  }
  return "";
}

}  // namespace hpsim::netlist_detail
