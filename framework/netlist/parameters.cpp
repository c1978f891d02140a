// Parameters: a file's `parameters:` and `include_parameters:`, the `--set` overrides, and
// the evaluation of values (expressions of parameters, checked against units).

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "framework/core/expression.hpp"
#include "framework/core/suggest.hpp"
#include "framework/core/units.hpp"
#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

namespace {

// The `$name` references in an expression's text.
std::vector<std::string> referenced_parameters(const std::string& text) {
  static const std::regex pattern(R"(\$([A-Za-z_][A-Za-z0-9_.]*))");
  std::vector<std::string> names;
  if (!expression_has_references(text)) return names;  // most values: no regex needed
  for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern);
       it != std::sregex_iterator(); ++it) {
    names.push_back((*it)[1].str());
  }
  return names;
}

}  // namespace

bool is_word(const std::string& text) {
  static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  // A unit alone is a word too: `road_class: A` is ISO 8608's class A, not one ampere; a
  // quantity has a number ("1 A").
  return std::regex_match(text, identifier) && text != "pi" && text != "g_n";
}

std::optional<Quantity> ModelParameters::get(std::string_view name) {
  auto found = entries_.find(name);
  if (found == entries_.end()) return std::nullopt;
  if (!found->second.value) {
    if (found->second.evaluating) fail_cycle(found->first);
    evaluate_in_order(found->first);
  }
  return found->second.value;
}

void ModelParameters::evaluate_in_order(const std::string& name) {
  // Depth first: a name is expanded (its references pushed above it) once, and evaluated
  // when it is on top again, its references then all known. The expanded names that are
  // not yet evaluated are the chain from `name` to the top.
  struct Pending {
    std::string name;
    bool expanded = false;
  };
  std::vector<Pending> stack{{name}};
  while (!stack.empty()) {
    Entry& entry = entries_.at(stack.back().name);
    if (entry.value) {
      stack.pop_back();
      continue;
    }
    if (!stack.back().expanded) {
      if (entry.evaluating) fail_cycle(stack.back().name);
      stack.back().expanded = true;
      entry.evaluating = true;
      evaluating_.push_back(stack.back().name);
      const std::vector<std::string> references = referenced_parameters(entry.source.text);
      for (auto it = references.rbegin(); it != references.rend(); ++it) {
        if (contains(*it)) stack.push_back({*it});
      }
      continue;
    }
    const std::string evaluated = std::move(stack.back().name);
    stack.pop_back();
    entry.value = loader_.evaluate(entry.source, fmt::format("parameter '{}'", evaluated));
    entry.evaluating = false;
    evaluating_.pop_back();
  }
}

void ModelParameters::fail_cycle(const std::string& name) const {
  std::vector<std::string> links;
  for (auto it = std::find(evaluating_.begin(), evaluating_.end(), name); it != evaluating_.end();
       ++it) {
    links.push_back("$" + *it);
  }
  links.push_back("$" + name);
  throw ModelError(entries_.find(name)->second.source.where,
                   fmt::format("parameter '{}' depends on itself: {}", name, chain_text(links)));
}

void ModelParameters::evaluate_all() {
  for (const std::string& name : declared_) {
    if (!word(name)) get(name);
  }
}

std::optional<std::string> ModelParameters::word(const std::string& name) const {
  // Every link of the chain followed gets the answer: evaluate_all asks about every
  // parameter, and a chain of n `$next` references would otherwise take n^2 steps.
  std::vector<std::string> chain;
  std::optional<std::string> result;
  std::set<std::string> visited;  // a cycle of references holds no word
  for (std::string current = name; visited.insert(current).second;) {
    if (auto known = words_.find(current); known != words_.end()) {
      result = known->second;
      break;
    }
    auto found = entries_.find(current);
    if (found == entries_.end()) break;
    chain.push_back(current);
    const std::string& text = found->second.source.text;
    if (is_word(text)) {
      result = text;
      break;
    }
    if (text.size() < 2 || text[0] != '$' || !is_word(text.substr(1)) ||
        entries_.count(text.substr(1)) == 0) {
      break;
    }
    current = text.substr(1);
  }
  for (const std::string& link : chain) words_[link] = result;
  return result;
}

std::string ModelParameters::override_note(const std::string& text) const {
  std::vector<std::string> pending = referenced_parameters(text);
  std::set<std::string> visited;
  std::vector<std::string> overrides;
  while (!pending.empty()) {
    const std::string name = pending.back();
    pending.pop_back();
    auto found = entries_.find(name);
    if (found == entries_.end() || !visited.insert(name).second) continue;
    const ValueSource& source = found->second.source;
    if (source.from_override) overrides.push_back(fmt::format("--set {}={}", name, source.text));
    for (std::string& next : referenced_parameters(source.text)) pending.push_back(std::move(next));
  }
  if (overrides.empty()) return "";
  std::sort(overrides.begin(), overrides.end());
  return fmt::format(" (with {})", join(overrides));
}

Quantity Loader::evaluate(const ValueSource& source, const std::string& context) {
  stop_if_interrupted(file_);
  try {
    return evaluate_expression(source.text,
                               [this](std::string_view name) { return parameters_.get(name); });
  } catch (const ExpressionError& error) {
    throw ModelError(at_offset(source.where, error.column()),
                     fmt::format("{}: {} in '{}'", context, error.what(), shown(source.text)));
  } catch (const UnitError& error) {
    throw ModelError(at_offset(source.where, error.column()),
                     fmt::format("{}: {} in '{}'", context, error.what(), shown(source.text)));
  }
}

double Loader::value_in_unit(const ValueSource& source, const std::string& context,
                             const std::string& unit) {
  const Quantity q = evaluate(source, context);
  const Quantity expected = parse_unit(unit);
  if (q.dimension.dimensionless() && is_plain_number(source.text)) return q.value * expected.value;
  if (q.dimension != expected.dimension) {
    throw ModelError(source.where, fmt::format("{}: '{}' has dimension {} but {} was expected{}",
                                               context, shown(source.text), q.dimension.name(),
                                               expected_unit_text(unit, expected.dimension),
                                               parameters_.override_note(source.text)));
  }
  return q.value;
}

void Loader::include_parameters(const YAML::Node& node) {
  if (!node) return;
  std::vector<YAML::Node> entries;
  if (node.IsScalar()) {
    entries.push_back(node);
  } else if (node.IsSequence()) {
    for (const YAML::Node& entry : node) entries.push_back(entry);
  } else {
    fail(node, "'include_parameters:' must be a file name or a list of file names");
  }
  for (const YAML::Node& entry : entries) {
    if (!entry.IsScalar()) fail(entry, "'include_parameters:' entries must be file names");
    const std::filesystem::path path = std::filesystem::path(file_).parent_path() / entry.Scalar();
    // A copy: the loader's reading of a node may mark it (yaml-cpp's lookups), and the
    // same file's node serves every instance.
    const ParsedFile& parsed = parsed_file(path.string(), "parameter", where(entry), std::string());
    const YAML::Node included = parsed.root;
    const std::shared_ptr<const std::vector<std::string>> included_lines = parsed.lines;
    if (!included.IsMap()) {
      throw ModelError(SourceLocation{path.string(), 1, 1},
                       "a parameter file must be a map of name: value");
    }
    std::set<std::string> seen;
    for (auto it = included.begin(); it != included.end(); ++it) {
      stop_if_interrupted(path.string());
      const SourceLocation key_location = location_of(path.string(), it->first);
      const std::string name = it->first.IsScalar() ? it->first.Scalar() : "";
      if (!is_identifier(name)) {
        throw ModelError(key_location, fmt::format("'{}' is not a valid parameter name", name));
      }
      if (!seen.insert(name).second) {
        throw ModelError(key_location, fmt::format("duplicate parameter '{}'", name));
      }
      if (!it->second.IsScalar()) {
        throw ModelError(location_of(path.string(), it->second),
                         fmt::format("parameter '{}' must be a value", name));
      }
      const SourceLocation value_location = location_of(path.string(), it->second);
      parameters_.add(name, ValueSource{it->second.Scalar(), value_location, it->second},
                      comment_at(*included_lines, value_location));
    }
  }
}

void Loader::load_parameters(const YAML::Node& node) {
  if (node) {
    if (!node.IsMap()) fail(node, "'parameters:' must be a map of name: value");
    check_map_keys(node, "parameters");
    for (auto it = node.begin(); it != node.end(); ++it) {
      stop_if_interrupted(file_);
      const std::string name = it->first.Scalar();
      if (!is_identifier(name))
        fail(it->first, fmt::format("'{}' is not a valid parameter name", name));
      if (!it->second.IsScalar())
        fail(it->second, fmt::format("parameter '{}' must be a value", name));
      ValueSource source = value_source(it->second);
      std::string comment = comment_at(*lines_, source.where);
      parameters_.add(name, std::move(source), std::move(comment));
    }
  }
}

void Loader::apply_parameter_overrides() {
  for (const auto& [name, text] : options_.overrides) {
    const SourceLocation where{fmt::format("--set {}={}", name, text), 0, 0};
    if (name.find('.') == std::string::npos) {
      if (!parameters_.contains(name)) {
        const std::string suggestion = did_you_mean(name, parameters_.names());
        throw ModelError(where,
                         fmt::format("the model has no parameter '{}'{}", name,
                                     suggestion.empty() ? " (to set a component parameter, write "
                                                          "component.parameter=value)"
                                                        : suggestion));
      }
      parameters_.entry(name).source = ValueSource{text, where, {}, true};
    } else {
      context_.component_overrides[name] = ValueSource{text, where, {}, true};
    }
  }
}

void Loader::record_parameter_lookups() {
  if (context_.lookups == nullptr) return;
  for (auto& [name, lookup] : *context_.lookups) {
    if (name.size() <= prefix_.size() || name.rfind(prefix_, 0) != 0) continue;
    const std::string local = name.substr(prefix_.size());
    if (local.find('.') != std::string::npos || !parameters_.contains(local)) continue;
    lookup.found = true;
    lookup.text = parameters_.entry(local).source.text;
    if (!parameters_.word(local)) lookup.value = parameters_.get(local);
  }
}

void Loader::record_model_parameters() {
  for (const std::string& name : parameters_.names()) {
    ModelParameter parameter;
    parameter.name = prefix_ + name;
    const ModelParameters::Entry& entry = parameters_.entry(name);
    parameter.text = entry.source.text;
    parameter.comment = entry.comment;
    parameter.location = entry.source.where;
    if (!parameters_.word(name)) parameter.value = parameters_.get(name);
    context_.model.parameters.push_back(std::move(parameter));
  }
}

void Loader::check_overrides_consumed(const Model& model) {
  for (const auto& [key, source] : context_.component_overrides) {
    if (context_.consumed_overrides.count(key) != 0) continue;
    const std::size_t dot = key.rfind('.');
    const std::string component = key.substr(0, dot);
    const std::string parameter = key.substr(dot + 1);
    const int index = model.find_component(component);
    if (index < 0) {
      throw ModelError(
          source.where,
          fmt::format("the model has no component '{}' (nor a subsystem of that name)", component));
    }
    std::vector<std::string> known;
    for (const auto& spec : model.components[index].component->declaration().parameters) {
      known.push_back(spec.name);
    }
    throw ModelError(source.where,
                     fmt::format("component '{}' ({}) has no parameter '{}'{} (parameters: {})",
                                 component, model.components[index].type->name, parameter,
                                 did_you_mean(parameter, known), join(known)));
  }
}

}  // namespace hpsim::netlist_detail
