#include "framework/core/describe.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace hpsim {

std::string first_sentence(const std::string& description) {
  std::string paragraph;
  std::size_t start = 0;
  while (start < description.size()) {
    const std::size_t end = std::min(description.find('\n', start), description.size());
    const std::string line = description.substr(start, end - start);
    if (line.empty() || (!paragraph.empty() && line.front() == ' ')) break;
    paragraph += (paragraph.empty() ? "" : " ") + line;
    start = end + 1;
  }
  for (std::size_t dot = paragraph.find(". "); dot != std::string::npos;
       dot = paragraph.find(". ", dot + 1)) {
    // "Eqs. 53-57" is not a sentence's end: the next one starts with a capital.
    if (dot + 2 < paragraph.size() &&
        std::isupper(static_cast<unsigned char>(paragraph[dot + 2]))) {
      return paragraph.substr(0, dot + 1);
    }
  }
  return paragraph;
}

namespace {

class DescribingReader final : public ParameterReader {
 public:
  std::optional<ParameterValue> read(const ParameterSpec&) override { return std::nullopt; }
  const Fluid& fluid() const override { return fluid_; }
  bool describing() const override { return true; }
  [[noreturn]] void fail(const std::string& parameter, const std::string& message) override {
    throw std::logic_error(parameter + ": " + message);
  }

 private:
  Fluid fluid_;
};

std::string kind_name(const ParameterSpec& spec) {
  switch (spec.kind) {
    case ParameterKind::kReal:
      return spec.unit.empty() || spec.unit == "1" ? "real" : spec.unit;
    case ParameterKind::kInteger:
      return "integer";
    case ParameterKind::kBoolean:
      return "true/false";
    case ParameterKind::kChoice: {
      std::string choices;
      for (const auto& c : spec.choices) choices += (choices.empty() ? "" : "|") + c;
      return choices;
    }
    case ParameterKind::kText:
      return "text";
    case ParameterKind::kRealList:
      return fmt::format("list of {}", spec.unit.empty() || spec.unit == "1" ? "real" : spec.unit);
  }
  return "";
}

std::string port_kind(const PortSpec& port) {
  const std::string unit = port.unit.empty() ? "" : fmt::format(" [{}]", port.unit);
  switch (port.direction) {
    case PortDirection::kInput:
      return (port.optional ? "signal input (optional)" : "signal input") + unit;
    case PortDirection::kOutput:
      return "signal output" + unit;
    case PortDirection::kAcausal:
      break;
  }
  const DomainInfo& info = domain_info(port.domain);
  return fmt::format("{} ({} [{}], {} [{}]){}", info.name, info.across_name, info.across_unit,
                     info.through_name, info.through_unit,
                     port.imposes_across ? ", imposes " + std::string(info.across_name) : "");
}

// "> 0 Pa", or the formula of bounds that depend on parameters.
std::string range_bounds(const Declaration& d, const RangeSpec& range) {
  return range.bounds_text.empty() ? range.bounds.to_string(d.range_unit(range))
                                   : range.bounds_text;
}

std::string default_of(const ParameterSpec& spec) {
  if (spec.required) return "required";
  return spec.default_text;
}

}  // namespace

Declaration declaration_of(const ComponentType& type) {
  DescribingReader reader;
  return construct_component(type, reader)->declaration();
}

std::string describe_text(const ComponentType& type) {
  const Declaration d = declaration_of(type);
  std::string text = fmt::format("{}\n{}\n", type.name, type.description);
  text += "\nports:\n";
  for (const auto& port : d.ports) {
    text += fmt::format("  {:<14} {} - {}\n", port.name, port_kind(port), port.description);
  }
  if (!d.parameters.empty()) text += "\nparameters:\n";
  for (const auto& p : d.parameters) {
    const std::string bounds = p.bounds.to_string(p.unit);
    text += fmt::format("  {:<20} [{}] {}{} - {}\n", p.name, kind_name(p), default_of(p),
                        bounds.empty() ? "" : ", " + bounds, p.description);
  }
  if (!d.variables.empty()) text += "\nvariables:\n";
  for (const auto& v : d.variables) {
    text += fmt::format("  {:<14} [{}] {} - {}\n", v.name, v.unit,
                        v.differential ? "differential" : "algebraic", v.description);
  }
  if (!d.observables.empty()) text += "\nobservables:\n";
  for (const auto& o : d.observables) {
    text += fmt::format("  {:<14} [{}] {}\n", o.name, o.unit, o.description);
  }
  if (!d.ranges.empty()) text += "\nphysical ranges (checked at every step):\n";
  for (const auto& range : d.ranges) {
    text += fmt::format("  {:<22} {} - {}\n", d.range_subject(range), range_bounds(d, range),
                        range.description);
  }
  return text;
}

std::string describe_markdown(const ComponentType& type) {
  const Declaration d = declaration_of(type);
  std::string text = fmt::format("## `{}`\n\n```\n{}\n```\n\n", type.name, type.description);
  text += "| port | kind | description |\n|---|---|---|\n";
  for (const auto& port : d.ports) {
    text += fmt::format("| `{}` | {} | {} |\n", port.name, port_kind(port), port.description);
  }
  if (!d.parameters.empty()) {
    text +=
        "\n| parameter | unit / kind | default | bounds | description |\n|---|---|---|---|---|\n";
    for (const auto& p : d.parameters) {
      text += fmt::format("| `{}` | {} | {} | {} | {} |\n", p.name, kind_name(p), default_of(p),
                          p.bounds.to_string(p.unit), p.description);
    }
  }
  if (!d.variables.empty() || !d.observables.empty()) {
    text += "\n| output | unit | description |\n|---|---|---|\n";
    for (const auto& v : d.variables) {
      text += fmt::format("| `{}` | {} | {} ({}) |\n", v.name, v.unit, v.description,
                          v.differential ? "differential state" : "algebraic variable");
    }
    for (const auto& o : d.observables) {
      text += fmt::format("| `{}` | {} | {} |\n", o.name, o.unit, o.description);
    }
  }
  if (!d.ranges.empty()) {
    text += "\n| physical range of | must be | why |\n|---|---|---|\n";
    for (const auto& range : d.ranges) {
      text += fmt::format("| {} | {} | {} |\n", d.range_subject(range), range_bounds(d, range),
                          range.description);
    }
  }
  return text + "\n";
}

std::string component_reference_markdown() {
  std::string text =
      "# Component reference\n\n"
      "Generated by `hpsim describe --all --markdown` from the registry; a test checks this "
      "file is current. Units are SI; netlist values may use any unit of the same dimension "
      "(see netlist-format.md). Pressures are absolute.\n\n";
  for (const ComponentType* type : Registry::instance().all()) {
    if (type->origin == "built-in") text += describe_markdown(*type);
  }
  return text;
}

}  // namespace hpsim
