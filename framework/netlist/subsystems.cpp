// Subsystems: a component entry that names a netlist file, loaded with the parameters its
// instance gives, nested to any depth short of a cycle, and seen from outside by its ports.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "framework/core/suggest.hpp"
#include "framework/netlist/loader_detail.hpp"
#include "framework/netlist/model_library.hpp"

namespace hpsim::netlist_detail {

namespace {

// "top.a.a.a.[250 more].a.a.a.a": the name of a deeply nested instance.
std::string shown_instance(const std::string& qualified) {
  std::vector<std::string> parts;
  std::stringstream names(qualified);
  for (std::string part; std::getline(names, part, '.');) parts.push_back(part);
  return chain_text(parts, ".");
}

// Subsystem files nested deeper than this are refused; a real model needs a handful of
// levels, and each level takes call stack.
constexpr std::size_t kMaxSubsystemNesting = 256;
// Enclosing subsystems that an error inside a deep nesting names, at each end.
constexpr std::size_t kShownEnclosingSubsystems = 4;

}  // namespace

void Loader::load_subsystem(const YAML::Node& root,
                            const std::vector<InstanceValue>& instance_values,
                            const SourceLocation& instance) {
  static const std::set<std::string> kSubsystemKeys = {
      "subsystem",  "description", "plugins",    "include_parameters",
      "parameters", "ports",       "components", "connections",
      "outputs",    "trim"};
  if (!root.IsMap())
    fail(root, "a subsystem file must be a YAML map with 'ports:' and 'components:'");
  check_map_keys(root, "subsystem");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (kSubsystemKeys.count(key) == 0) {
      fail(it->first, fmt::format("unknown key '{}' in a subsystem file (expected one of: "
                                  "subsystem, description, plugins, include_parameters, "
                                  "parameters, ports, components, connections, outputs, trim; "
                                  "fluid and simulation belong to the top-level model)",
                                  key));
    }
  }
  load_plugins(root["plugins"]);
  include_parameters(root["include_parameters"]);
  load_parameters(root["parameters"]);
  for (const InstanceValue& value : instance_values) {
    if (!parameters_.contains(value.name)) {
      throw ModelError(
          value.where,
          fmt::format("subsystem '{}' has no parameter '{}'{} (parameters: {})",
                      prefix_.substr(0, prefix_.size() - 1), value.name,
                      did_you_mean(value.name, parameters_.names()), join(parameters_.names())));
    }
    if (value.quantity) {
      parameters_.set_value(value.name, *value.quantity, value.where);
    } else {
      parameters_.set_word(value.name, value.word, value.where);
    }
  }
  for (const std::string& name : parameters_.names()) {
    if (parameters_.entry(name).source.text == "required" && !parameters_.entry(name).value) {
      throw ModelError(instance, fmt::format("subsystem '{}' needs parameter '{}' (declared "
                                             "'required' in {})",
                                             prefix_.substr(0, prefix_.size() - 1), name, file_));
    }
  }
  parameters_.evaluate_all();
  record_parameter_lookups();
  const std::size_t record = context_.model.subsystems.size();
  const std::size_t first_parameter = context_.model.parameters.size();
  record_model_parameters();
  context_.model.subsystems.push_back(
      SubsystemInstance{prefix_.substr(0, prefix_.size() - 1),
                        file_,
                        instance,
                        first_parameter,
                        context_.model.parameters.size() - first_parameter,
                        {}});
  if (!root["components"]) fail(root, "the subsystem has no 'components:' section");
  load_components(root["components"], context_.model);
  load_connections(root["connections"], context_.model);
  resolve_observed_inputs(context_.model);
  load_ports(root["ports"]);
  for (const auto& [name, refs] : scope_.ports)
    context_.model.subsystems[record].ports.emplace_back(name, refs);
  if (const YAML::Node outputs = root["outputs"]) {
    if (!outputs.IsMap())
      fail(outputs, "a subsystem's 'outputs:' must be a map {name: component.item}");
    check_map_keys(outputs, "outputs");
    for (auto it = outputs.begin(); it != outputs.end(); ++it) {
      const std::string name = it->first.Scalar();
      scope_.outputs.emplace(name, resolve_output_entry(name, it->second));
    }
  }
  load_trim(root["trim"], context_.model);
}

void Loader::load_ports(const YAML::Node& node) {
  if (!node) return;
  if (!node.IsMap())
    fail(node, "'ports:' must be a map of name: component.port (or a list of them)");
  check_map_keys(node, "ports");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (!is_identifier(name)) fail(it->first, fmt::format("'{}' is not a valid port name", name));
    std::vector<PortRef>& refs = scope_.ports[name];
    // `name: ~` is a port of the interface this variant does not use (a passive damper's
    // command): what it is wired to outside stays unconnected here.
    if (it->second.IsNull()) continue;
    std::vector<YAML::Node> targets;
    if (it->second.IsSequence()) {
      // A copy: `it->second` lives in a temporary that a range-for would outlive.
      const YAML::Node list = it->second;
      for (const YAML::Node& target : list) targets.push_back(target);
    } else {
      targets.push_back(it->second);
    }
    for (const YAML::Node& target : targets) {
      bool direct = true;
      for (const PortRef& ref : resolve_ports(target, context_.model, direct)) refs.push_back(ref);
    }
  }
}

void Loader::instantiate_subsystem(const std::string& name, const YAML::Node& key,
                                   const YAML::Node& entry) {
  const YAML::Node file_node = entry["subsystem"];
  if (!file_node.IsScalar()) fail(file_node, "'subsystem:' must name a netlist file");
  if (entry["type"])
    fail(entry["type"], fmt::format("'{}' has both 'type:' and 'subsystem:'", name));
  // `$name` in the path stands for a word parameter: "../dampers/$damper.yaml".
  std::string relative = file_node.Scalar();
  static const std::regex reference(R"(\$([A-Za-z_][A-Za-z0-9_]*))");
  std::smatch match;
  while (std::regex_search(relative, match, reference)) {
    const std::optional<std::string> word = parameters_.word(match[1].str());
    if (!word) {
      fail(file_node,
           fmt::format("subsystem '{}': '${}' in the file name is not a parameter holding "
                       "a word",
                       name, match[1].str()));
    }
    relative.replace(static_cast<std::size_t>(match.position(0)),
                     static_cast<std::size_t>(match.length(0)), *word);
  }
  std::vector<std::string> searched;
  const std::string child_file = find_model_file(relative, file_, &searched);
  if (child_file.empty()) {
    fail(file_node, fmt::format("subsystem '{}': no file '{}' on the model search path "
                                "(looked for {})",
                                name, relative, join(searched)));
  }
  // Resolved, so that a link back to a file being loaded (`loop -> .`, then
  // `subsystem: loop/self.yaml`) is the cycle it is and not an endless nesting.
  const std::string identity = file_identity(child_file);
  const auto ancestor =
      std::find(context_.canonical_stack.begin(), context_.canonical_stack.end(), identity);
  if (ancestor != context_.canonical_stack.end()) {
    const std::string& ancestor_file =
        context_.file_stack[static_cast<std::size_t>(ancestor - context_.canonical_stack.begin())];
    fail(file_node,
         fmt::format("subsystem '{}' includes itself: {} is already being loaded{}", name,
                     child_file,
                     ancestor_file == child_file ? "" : fmt::format(" (as {})", ancestor_file)));
  }
  const std::size_t level = context_.file_stack.size();  // the top-level netlist is level 0
  if (level > kMaxSubsystemNesting) {
    std::vector<std::string> links = context_.file_stack;
    links.push_back(child_file);
    fail(file_node, fmt::format("subsystem '{}' would be nested {} levels deep, more than the "
                                "limit of {}: {}",
                                name, level, kMaxSubsystemNesting, chain_text(links)));
  }
  const ParsedFile& parsed = parsed_file(child_file, "subsystem", where(file_node),
                                         fmt::format("\n  in subsystem '{}{}' instantiated at {}",
                                                     prefix_, name, where(key).to_string()));
  const YAML::Node root = parsed.root;
  // The instance's parameters are evaluated here, in the instantiating file.
  std::vector<InstanceValue> values;
  auto instance_value = [&](const std::string& parameter, const ValueSource& source) {
    std::optional<std::string> word;
    if (is_word(source.text)) word = source.text;
    if (source.text.size() > 1 && source.text[0] == '$')
      word = parameters_.word(source.text.substr(1));
    if (word) return InstanceValue{parameter, std::nullopt, *word, source.where};
    return InstanceValue{
        parameter, evaluate(source, fmt::format("subsystem '{}': parameter '{}'", name, parameter)),
        "", source.where};
  };
  for (auto it = entry.begin(); it != entry.end(); ++it) {
    const std::string parameter = it->first.Scalar();
    if (parameter == "subsystem") continue;
    values.push_back(instance_value(parameter, value_source(it->second)));
  }
  const std::string qualified = prefix_ + name;
  for (const auto& [override_key, source] : context_.component_overrides) {
    if (override_key.rfind(qualified + ".", 0) != 0) continue;
    const std::string parameter = override_key.substr(qualified.size() + 1);
    if (parameter.find('.') != std::string::npos) continue;  // a component inside it
    values.push_back(instance_value(parameter, source));
    context_.consumed_overrides.insert(override_key);
  }
  context_.file_stack.push_back(child_file);
  context_.canonical_stack.push_back(identity);
  Loader child(child_file, parsed.lines, context_, qualified + ".");
  try {
    child.load_subsystem(root, values, where(key));
  } catch (const ModelError& error) {
    throw ModelError(error.where(),
                     error.message() + enclosing_subsystem_line(level, qualified, child_file, key));
  } catch (const YAML::Exception& error) {
    throw ModelError(SourceLocation{child_file, error.mark.line + 1, error.mark.column + 1},
                     "unexpected YAML structure: " + error.msg +
                         enclosing_subsystem_line(level, qualified, child_file, key));
  }
  context_.file_stack.pop_back();
  context_.canonical_stack.pop_back();
  scope_.subsystems[name] = std::make_unique<Scope>(child.take_scope());
}

std::string Loader::enclosing_subsystem_line(std::size_t level, const std::string& qualified,
                                             const std::string& child_file, const YAML::Node& key) {
  // The innermost level an error passes first; the levels between the innermost and the
  // outermost few are summed up in one line.
  if (context_.failed_level == 0) context_.failed_level = level;
  const std::size_t innermost = context_.failed_level;
  if (level + kShownEnclosingSubsystems > innermost || level <= kShownEnclosingSubsystems) {
    return fmt::format("\n  in subsystem '{}' ({}) instantiated at {}", shown_instance(qualified),
                       child_file, where(key).to_string());
  }
  if (level + kShownEnclosingSubsystems == innermost) {
    return fmt::format("\n  ... in {} more enclosing subsystems",
                       innermost - 2 * kShownEnclosingSubsystems);
  }
  return "";
}

}  // namespace hpsim::netlist_detail
