// Outputs: `outputs:` (an item, in a unit of its own, or an expression over items), and the
// references to a component's item, a subsystem's output or a path into nested subsystems
// that outputs, expressions, observed inputs and trim targets make.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/domain.hpp"
#include "framework/core/expression.hpp"
#include "framework/core/suggest.hpp"
#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

void Loader::resolve_observed_inputs(Model& model) {
  for (const auto& [index, entry] : observing_components_) {
    ComponentInstance& instance = model.components[index];
    for (const std::string& parameter : instance.component->declaration().observed_inputs) {
      Output source =
          resolve_output(parameter, entry[parameter],
                         fmt::format("component '{}': parameter '{}'", instance.name, parameter));
      if (source.component == index) {
        fail(entry[parameter], fmt::format("component '{}': '{}' names the component itself",
                                           instance.name, parameter));
      }
      instance.observed_inputs.push_back(std::move(source));
    }
  }
}

void Loader::load_outputs(const YAML::Node& node, Model& model) {
  std::vector<std::pair<std::string, YAML::Node>> requests;
  if (!node) {
    for (std::size_t c = 0; c < model.components.size(); ++c) {
      const ComponentInstance& instance = model.components[c];
      const Declaration& declaration = instance.component->declaration();
      for (std::size_t o = 0; o < declaration.observables.size(); ++o) {
        model.outputs.push_back(Output{instance.name + "." + declaration.observables[o].name,
                                       declaration.observables[o].unit, static_cast<int>(c),
                                       OutputSource::kObservable, static_cast<int>(o),
                                       instance.location});
      }
    }
    return;
  }
  if (node.IsMap()) {
    check_map_keys(node, "outputs");
    for (auto it = node.begin(); it != node.end(); ++it)
      requests.emplace_back(it->first.Scalar(), it->second);
  } else if (node.IsSequence()) {
    for (const YAML::Node& element : node) {
      if (!element.IsScalar()) fail(element, "an output must be 'component.name'");
      requests.emplace_back(element.Scalar(), element);
    }
  } else {
    fail(node, "'outputs:' must be a map {name: component.observable} or a list");
  }
  std::set<std::string> names;
  for (const auto& [name, target] : requests) {
    stop_if_interrupted(file_);
    if (!names.insert(name).second) fail(target, fmt::format("duplicate output name '{}'", name));
    model.outputs.push_back(resolve_output_entry(name, target));
  }
}

Output Loader::resolve_output_entry(const std::string& name, const YAML::Node& entry) {
  if (!entry.IsMap()) return resolve_output(name, entry);
  check_map_keys(entry, "output");
  for (auto it = entry.begin(); it != entry.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key != "of" && key != "value" && key != "unit") {
      fail(it->first, fmt::format("output '{}': unknown key '{}' (expected 'of' or 'value', and "
                                  "'unit'){}",
                                  name, key, did_you_mean(key, {"of", "value", "unit"})));
    }
  }
  if (entry["of"] && entry["value"]) {
    fail(entry["value"],
         fmt::format("output '{}' has both 'of:' (an item) and 'value:' (an expression): give one",
                     name));
  }
  if (!entry["of"] && !entry["value"]) {
    fail(entry, fmt::format("output '{}' needs 'of: component.item' or 'value: EXPRESSION'", name));
  }
  const YAML::Node what = entry["of"] ? entry["of"] : entry["value"];
  Output output = entry["of"] ? resolve_output(name, what) : expression_output(name, what);
  const YAML::Node unit = entry["unit"];
  if (!unit) return output;
  if (!unit.IsScalar()) fail(unit, fmt::format("output '{}': 'unit' must be a unit", name));
  Quantity display;
  try {
    display = parse_unit(unit.Scalar());
  } catch (const UnitError& error) {
    fail(unit, fmt::format("output '{}': unit '{}': {}", name, unit.Scalar(), error.what()));
  }
  Quantity natural;
  try {
    natural = parse_unit(output.unit);
  } catch (const UnitError&) {
    fail(unit, fmt::format("output '{}': {} is in '{}', which has no conversion", name,
                           what.Scalar(), output.unit));
  }
  if (display.dimension != natural.dimension) {
    fail(unit, fmt::format("output '{}': unit '{}' has dimension {}, but {} is in {}", name,
                           unit.Scalar(), display.dimension.name(), what.Scalar(),
                           natural.dimension.name()));
  }
  output.unit = unit.Scalar();
  output.scale = display.value / natural.value;
  return output;
}

Output Loader::expression_output(const std::string& name, const YAML::Node& value) {
  const std::string role = fmt::format("output '{}'", name);
  if (!value.IsScalar()) {
    fail(value, fmt::format("{}: 'value' must be an expression over items, such as "
                            "'1000 * (body.z - wheel.z)'",
                            role));
  }
  const ValueSource source = value_source(value);
  Output output;
  output.name = name;
  output.source = OutputSource::kExpression;
  output.location = where(value);
  const auto item = [&](std::string_view text, std::size_t column) {
    const SourceLocation at = at_offset(source.where, column);
    Output operand = resolve_reference(name, std::string(text), at, role);
    Dimension dimension;
    try {
      dimension = parse_unit(operand.unit).dimension;
    } catch (const UnitError&) {
      throw ModelError(at, fmt::format("{}: {} is in '{}', which has no dimension hpsim knows",
                                       role, text, operand.unit));
    }
    output.operands.push_back(std::move(operand));
    return dimension;
  };
  try {
    output.expression = std::make_shared<const ItemExpression>(
        source.text, [this](std::string_view parameter) { return parameters_.get(parameter); },
        item);
  } catch (const ExpressionError& error) {
    throw ModelError(at_offset(source.where, error.column()),
                     fmt::format("{}: {} in '{}'", role, error.what(), shown(source.text)));
  }
  output.unit = output.expression->dimension().name();
  return output;
}

Output Loader::resolve_output(const std::string& name, const YAML::Node& target,
                              const std::string& role_text) const {
  const std::string role = role_text.empty() ? fmt::format("output '{}'", name) : role_text;
  if (!target.IsScalar()) fail(target, fmt::format("{} must name 'component.observable'", role));
  return resolve_reference(name, target.Scalar(), where(target), role);
}

// "component.item" in this file, "instance.output" of a subsystem (its named output), or a
// path into it ("front_left.damper.p_rebound").
Output Loader::resolve_reference(const std::string& name, const std::string& text,
                                 const SourceLocation& at, const std::string& role) const {
  const Scope* scope = &scope_;
  std::string rest = text;
  while (true) {
    const std::size_t dot = rest.find('.');
    if (dot == std::string::npos) {
      throw ModelError(at, fmt::format("{}: '{}' is not of the form 'component.name'", role, text));
    }
    const std::string head = rest.substr(0, dot);
    const std::string tail = rest.substr(dot + 1);
    if (auto local = scope->components.find(head); local != scope->components.end()) {
      return component_output(name, local->second, tail, at, role);
    }
    auto sub = scope->subsystems.find(head);
    if (sub == scope->subsystems.end()) {
      std::vector<std::string> names;
      for (const auto& [component, index] : scope->components) names.push_back(component);
      for (const auto& [subsystem, inner] : scope->subsystems) names.push_back(subsystem);
      throw ModelError(at, fmt::format("{}: unknown component '{}' in '{}'{}", role, head, text,
                                       did_you_mean(head, names)));
    }
    const Scope& inner = *sub->second;
    // The last name of a path is one of the subsystem's outputs, even where a component
    // inside it has the same name ("controller.command" of a subsystem whose output
    // `command` is its component `command`'s signal).
    if (tail.find('.') == std::string::npos) {
      auto found = inner.outputs.find(tail);
      if (found == inner.outputs.end()) {
        std::vector<std::string> available;
        for (const auto& [output_name, output] : inner.outputs) available.push_back(output_name);
        const std::string component_note =
            inner.components.count(tail) > 0
                ? fmt::format(" ('{}' is one of its components: name one of its items, '{}.{}.x')",
                              tail, head, tail)
                : did_you_mean(tail, available);
        throw ModelError(
            at, fmt::format("{}: subsystem '{}' ({}) has no output '{}'{} (outputs: {})", role,
                            head, inner.file, tail, component_note, join(available)));
      }
      Output output = found->second;
      output.name = name;
      output.location = at;
      return output;
    }
    scope = &inner;
    rest = tail;
  }
}

Output Loader::component_output(const std::string& name, int index, const std::string& item,
                                const SourceLocation& at, const std::string& role) const {
  const Model& model = context_.model;
  const Declaration& declaration = model.components[index].component->declaration();
  Output output{name, "", index, OutputSource::kObservable, -1, at};
  if (int o = declaration.find_observable(item); o >= 0) {
    output.index = o;
    output.unit = declaration.observables[o].unit;
  } else if (int p = declaration.find_port(item); p >= 0) {
    output.source = OutputSource::kAcross;
    output.index = p;
    output.unit = declaration.ports[p].across_unit();
  } else if (int v = declaration.find_variable(item); v >= 0) {
    output.source = OutputSource::kVariable;
    output.index = v;
    output.unit = declaration.variables[v].unit;
  } else {
    std::vector<std::string> available;
    for (const auto& spec : declaration.observables) available.push_back(spec.name);
    for (const auto& spec : declaration.ports) available.push_back(spec.name);
    for (const auto& spec : declaration.variables) available.push_back(spec.name);
    throw ModelError(
        at, fmt::format("{}: component '{}' ({}) has no observable, port or "
                        "variable '{}'{} (available: {})",
                        role, model.components[index].name, model.components[index].type->name,
                        item, did_you_mean(item, available), join(available)));
  }
  return output;
}

}  // namespace hpsim::netlist_detail
