// The `trim:` section, and the search for the component parameters each trim unknown acts
// on.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/units.hpp"
#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

namespace {

// A unit of scale 1 (SI) to show a value of dimension `dimension` in: a named one where
// there is one ("N" rather than "kg*m*s^-2").
std::string coherent_unit(const Dimension& dimension) {
  static const char* const kNamed[] = {"N",   "Pa",  "J",     "W",      "N/m",    "N*s/m", "N*m",
                                       "m/s", "m^3", "m^3/s", "kg*m^2", "kg/m^3", "1/s"};
  for (const char* name : kNamed) {
    if (parse_unit(name).dimension == dimension) return name;
  }
  return dimension.to_string();
}

// The step by which the search for a trim unknown's effects moves it.
double trim_probe_step(const TrimUnknown& unknown) {
  return 1e-3 * (unknown.value != 0.0 ? std::fabs(unknown.value) : 1.0);
}

// The model loaded with the trim unknowns moved by `steps`. Every unknown is set, the
// unmoved ones to their values: the trim solves them as independent values, though the
// netlist may give one's first guess as an expression of another.
Model load_with_trim_steps(ParsedNetlist& netlist, const LoadOptions& options, const Model& model,
                           const std::vector<double>& steps) {
  LoadOptions moved = options;
  std::vector<std::string> shown;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const TrimUnknown& unknown = model.trim.unknowns[k];
    const std::string value = fmt::format("{:.17g}{}", unknown.value + steps[k],
                                          unknown.unit == "1" ? "" : " " + unknown.unit);
    moved.overrides.emplace_back(unknown.name, value);
    if (steps[k] != 0.0) shown.push_back(fmt::format("{} = {}", unknown.name, value));
  }
  try {
    return load_parsed(netlist, moved, nullptr);
  } catch (const ModelError& error) {
    const TrimUnknown& first =
        model.trim.unknowns[std::find_if(steps.begin(), steps.end(),
                                         [](double step) { return step != 0.0; }) -
                            steps.begin()];
    throw ModelError(first.location,
                     fmt::format("trim unknown '{}': to find what the trim acts on, the model was "
                                 "loaded with {}, which failed:\n  {}",
                                 first.name, join(shown), error.what()));
  }
}

// What in `moved` (the model loaded with trim unknown `unknown` moved) differs from
// `model` must be real parameters of the same components; anything else is an error.
void compare_for_trim(const Model& model, const Model& moved, const TrimUnknown& unknown,
                      const std::function<void(int, int, double, double)>& real_changed) {
  const auto refuse = [&](const std::string& what) {
    throw ModelError(unknown.location,
                     fmt::format("trim unknown '{}' {}: a trim unknown may only act on real "
                                 "parameters of the components' equations",
                                 unknown.name, what));
  };
  if (moved.components.size() != model.components.size()) refuse("changes the model's components");
  for (std::size_t c = 0; c < model.components.size(); ++c) {
    const ComponentInstance& instance = model.components[c];
    if (moved.components[c].name != instance.name) refuse("changes the model's components");
    const Declaration& before = instance.component->declaration();
    const Declaration& after = moved.components[c].component->declaration();
    if (after.parameters.size() != before.parameters.size() ||
        after.variables.size() != before.variables.size() ||
        after.ports.size() != before.ports.size() || after.modes.size() != before.modes.size() ||
        after.zero_crossings.size() != before.zero_crossings.size()) {
      refuse(fmt::format("changes the interface of component '{}'", instance.name));
    }
    for (std::size_t v = 0; v < before.variables.size(); ++v) {
      if (after.variables[v].start != before.variables[v].start) {
        refuse(fmt::format("changes the start value of '{}.{}'", instance.name,
                           before.variables[v].name));
      }
    }
    for (std::size_t p = 0; p < before.ports.size(); ++p) {
      if (after.ports[p].start != before.ports[p].start) {
        refuse(fmt::format("changes the start value at port '{}.{}'", instance.name,
                           before.ports[p].name));
      }
    }
    for (std::size_t m = 0; m < before.modes.size(); ++m) {
      if (after.modes[m].initial != before.modes[m].initial) {
        refuse(
            fmt::format("changes the start of mode '{}.{}'", instance.name, before.modes[m].name));
      }
    }
    for (std::size_t p = 0; p < before.parameters.size(); ++p) {
      const ParameterValue& was = before.parameter_values[p];
      const ParameterValue& is = after.parameter_values[p];
      const ParameterSpec& spec = before.parameters[p];
      if (spec.kind == ParameterKind::kReal) {
        if (is.real != was.real)
          real_changed(static_cast<int>(c), static_cast<int>(p), was.real, is.real);
      } else if (is.integer != was.integer || is.boolean != was.boolean || is.text != was.text ||
                 is.list != was.list) {
        refuse(fmt::format("changes parameter '{}' of component '{}', which is not a real number",
                           spec.name, instance.name));
      }
    }
  }
}

}  // namespace

void Loader::load_trim(const YAML::Node& node, Model& model) {
  if (!node) return;
  const char* const kShape =
      "'trim:' must be a map {unknowns: [parameter, ...], targets: {component.item: value, ...}} "
      "(and optionally hold: {component.port: value, ...})";
  if (!node.IsMap()) fail(node, kShape);
  check_map_keys(node, "trim");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key != "unknowns" && key != "targets" && key != "hold") {
      fail(it->first,
           fmt::format("unknown key '{}' in 'trim:' (expected unknowns, targets and hold)", key));
    }
  }
  const YAML::Node unknowns = node["unknowns"];
  const YAML::Node targets = node["targets"];
  if (!unknowns || !targets) fail(node, kShape);
  if (!unknowns.IsSequence() || unknowns.size() == 0) {
    fail(unknowns,
         "trim 'unknowns:' must be a non-empty list of parameters to solve for: names "
         "of this file's parameters, or component.parameter");
  }
  if (!targets.IsMap() || targets.size() == 0) {
    fail(targets,
         "trim 'targets:' must be a non-empty map {component.item: value}: what must "
         "sit at that value at rest (a state, a port's across value or an observable)");
  }
  check_map_keys(targets, "trim targets");
  Trim section;
  for (const YAML::Node& entry : unknowns) {
    TrimUnknown unknown = trim_unknown(entry, model);
    for (const std::vector<TrimUnknown>* listed : {&section.unknowns, &model.trim.unknowns}) {
      for (const TrimUnknown& other : *listed) {
        if (other.name == unknown.name) {
          fail(entry, fmt::format("trim unknown '{}' is already solved for (listed at {})",
                                  unknown.name, other.location.to_string()));
        }
      }
    }
    section.unknowns.push_back(std::move(unknown));
  }
  for (auto it = targets.begin(); it != targets.end(); ++it) {
    stop_if_interrupted(file_);
    const std::string text = it->first.Scalar();
    TrimTarget target;
    target.name = prefix_ + text;
    target.location = where(it->first);
    target.source = resolve_output(target.name, it->first, fmt::format("trim target '{}'", text));
    if (target.source.source == OutputSource::kExpression) {
      fail(it->first, fmt::format("trim target '{}' is an expression output: a trim target "
                                  "names a state, a port or an observable (one of its items)",
                                  text));
    }
    if (!it->second.IsScalar()) {
      fail(it->second, fmt::format("trim target '{}' must be a value in {}", text,
                                   target.source.unit.empty() ? "1" : target.source.unit));
    }
    target.value = value_in_unit(value_source(it->second), fmt::format("trim target '{}'", text),
                                 target.source.unit);
    for (const std::vector<TrimTarget>* listed : {&section.targets, &model.trim.targets}) {
      for (const TrimTarget& other : *listed) {
        if (other.source.component == target.source.component &&
            other.source.source == target.source.source &&
            other.source.index == target.source.index) {
          fail(it->first, fmt::format("trim target '{}' is already a target (at {})", text,
                                      other.location.to_string()));
        }
      }
    }
    section.targets.push_back(std::move(target));
  }
  if (const YAML::Node holds = node["hold"]) {
    if (!holds.IsMap() || holds.size() == 0) {
      fail(holds,
           "trim 'hold:' must be a non-empty map {component.port: value} of signal "
           "outputs held at that value while the trim is solved");
    }
    check_map_keys(holds, "trim hold");
    for (auto it = holds.begin(); it != holds.end(); ++it) {
      const std::string text = it->first.Scalar();
      TrimHold hold;
      hold.name = prefix_ + text;
      hold.location = where(it->first);
      hold.source = resolve_output(hold.name, it->first, fmt::format("trim hold '{}'", text));
      const bool signal_output = hold.source.source == OutputSource::kAcross &&
                                 model.components[hold.source.component]
                                         .component->declaration()
                                         .ports[hold.source.index]
                                         .direction == PortDirection::kOutput;
      if (!signal_output) {
        fail(it->first, fmt::format("trim hold '{}' must name a signal output (the port that "
                                    "drives a signal, as a road's y)",
                                    text));
      }
      if (!it->second.IsScalar())
        fail(it->second, fmt::format("trim hold '{}' must be a value", text));
      hold.value = value_in_unit(value_source(it->second), fmt::format("trim hold '{}'", text),
                                 hold.source.unit);
      section.holds.push_back(std::move(hold));
    }
  }
  if (section.unknowns.size() != section.targets.size()) {
    std::vector<std::string> unknown_names, target_names;
    for (const TrimUnknown& unknown : section.unknowns) unknown_names.push_back(unknown.name);
    for (const TrimTarget& target : section.targets) target_names.push_back(target.name);
    fail(node, fmt::format("'trim:' solves {} unknown{} ({}) for {} target{} ({}): it needs as "
                           "many targets as unknowns, one condition for each value it solves",
                           unknown_names.size(), unknown_names.size() == 1 ? "" : "s",
                           join(unknown_names), target_names.size(),
                           target_names.size() == 1 ? "" : "s", join(target_names)));
  }
  if (model.trim.empty()) model.trim.location = where(node);
  for (TrimUnknown& unknown : section.unknowns) model.trim.unknowns.push_back(std::move(unknown));
  for (TrimTarget& target : section.targets) model.trim.targets.push_back(std::move(target));
  for (TrimHold& hold : section.holds) model.trim.holds.push_back(std::move(hold));
}

TrimUnknown Loader::trim_unknown(const YAML::Node& entry, const Model& model) {
  if (!entry.IsScalar()) fail(entry, "a trim unknown must be a parameter name");
  const std::string text = entry.Scalar();
  TrimUnknown unknown;
  unknown.name = prefix_ + text;
  unknown.location = where(entry);
  const std::size_t dot = text.find('.');
  if (dot == std::string::npos) {
    if (!parameters_.contains(text)) {
      fail(entry, fmt::format("trim unknown '{}': this file has no parameter '{}' (parameters: "
                              "{}; a component's is named component.parameter)",
                              text, text, join(parameters_.names())));
    }
    if (const std::optional<std::string> word = parameters_.word(text)) {
      fail(entry, fmt::format("trim unknown '{}' holds the word '{}': a trim solves for a number",
                              text, *word));
    }
    const Quantity value = *parameters_.get(text);
    unknown.value = value.value;
    unknown.unit = coherent_unit(value.dimension);
    return unknown;
  }
  const std::string component = text.substr(0, dot);
  const std::string parameter = text.substr(dot + 1);
  const auto local = scope_.components.find(component);
  if (local == scope_.components.end()) {
    fail(entry,
         fmt::format("trim unknown '{}': this file has no component '{}'{}", text, component,
                     scope_.subsystems.count(component) > 0
                         ? " (it is a subsystem: trim a parameter inside it in its own file, or "
                           "pass it a parameter of this file to trim)"
                         : ""));
  }
  const Declaration& declaration = model.components[local->second].component->declaration();
  const int index = declaration.find_parameter(parameter);
  if (index < 0 || declaration.parameters[index].kind != ParameterKind::kReal) {
    std::vector<std::string> reals;
    for (const ParameterSpec& spec : declaration.parameters) {
      if (spec.kind == ParameterKind::kReal) reals.push_back(spec.name);
    }
    fail(entry, fmt::format("trim unknown '{}': component '{}' ({}) has no real parameter '{}' "
                            "(real parameters: {})",
                            text, component, model.components[local->second].type->name, parameter,
                            join(reals)));
  }
  unknown.value = declaration.parameter_values[index].real;
  const std::string& unit = declaration.parameters[index].unit;
  unknown.unit = unit.empty() ? "1" : unit;
  return unknown;
}

void find_trim_effects(ParsedNetlist& netlist, const LoadOptions& options, Model& model) {
  const std::size_t n = model.trim.unknowns.size();
  std::vector<double> steps(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    TrimUnknown& unknown = model.trim.unknowns[k];
    steps.assign(n, 0.0);
    steps[k] = trim_probe_step(unknown);
    const Model moved = load_with_trim_steps(netlist, options, model, steps);
    compare_for_trim(model, moved, unknown, [&](int c, int p, double was, double is) {
      unknown.effects.push_back(TrimEffect{c, p, (is - was) / steps[k]});
    });
    if (unknown.effects.empty()) {
      throw ModelError(unknown.location,
                       fmt::format("trim unknown '{}' acts on no component parameter: no value "
                                   "of it could move a target",
                                   unknown.name));
    }
  }
  // All moved back at once: each parameter must move by the sum of its slopes' steps.
  for (std::size_t k = 0; k < n; ++k) steps[k] = -trim_probe_step(model.trim.unknowns[k]);
  const Model moved = load_with_trim_steps(netlist, options, model, steps);
  std::map<std::pair<int, int>, std::pair<double, double>> expected;  // change, its scale
  std::map<std::pair<int, int>, std::size_t> first_unknown;
  for (std::size_t k = 0; k < n; ++k) {
    for (const TrimEffect& effect : model.trim.unknowns[k].effects) {
      auto& [change, scale] = expected[{effect.component, effect.parameter}];
      change += effect.slope * steps[k];
      scale += std::fabs(effect.slope * steps[k]);
      first_unknown.emplace(std::make_pair(effect.component, effect.parameter), k);
    }
  }
  compare_for_trim(
      model, moved, model.trim.unknowns.front(), [&](int c, int p, double was, double is) {
        const auto found = expected.find({c, p});
        const double change = found == expected.end() ? 0.0 : found->second.first;
        const double scale = found == expected.end() ? 0.0 : found->second.second;
        if (std::fabs(is - was - change) <= 1e-9 * std::max(std::fabs(was), scale)) return;
        const ComponentInstance& instance = model.components[c];
        const TrimUnknown& unknown =
            model.trim.unknowns[found == expected.end() ? 0 : first_unknown[{c, p}]];
        throw ModelError(
            unknown.location,
            fmt::format("trim unknown '{}' acts on parameter '{}' of component '{}' "
                        "({}) nonlinearly: a trim unknown must reach the parameters "
                        "it sets linearly (through sums, and products with fixed "
                        "values)",
                        unknown.name, instance.component->declaration().parameters[p].name,
                        instance.name, instance.type->name));
      });
}

}  // namespace hpsim::netlist_detail
