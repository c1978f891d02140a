// Components: plugins that add component types, a component's type, its parameters read
// from its netlist entry, and the instance built from them.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/core/describe.hpp"
#include "framework/core/plugin.hpp"
#include "framework/core/suggest.hpp"
#include "framework/core/units.hpp"
#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

void Loader::load_plugins(const YAML::Node& node) {
  if (!node) return;
  if (!node.IsSequence()) fail(node, "'plugins:' must be a list of shared-library paths");
  for (const YAML::Node& entry : node) {
    if (!entry.IsScalar()) fail(entry, "'plugins:' entries must be file paths");
    std::filesystem::path path = entry.Scalar();
    if (path.is_relative()) path = std::filesystem::path(file_).parent_path() / path;
    try {
      load_plugin(path.string());
    } catch (const PluginError& error) {
      fail(entry, error.what());
    }
  }
}

// Reads a component's parameters from its netlist entry (and --set overrides).
class NetlistParameterReader final : public ParameterReader {
 public:
  NetlistParameterReader(Loader& loader, const Model& model, std::string component,
                         std::string type, const YAML::Node& entry)
      : loader_(loader),
        model_(model),
        component_(std::move(component)),
        type_(std::move(type)),
        entry_(entry) {}

  std::optional<ParameterValue> read(const ParameterSpec& spec) override {
    std::optional<ValueSource> source = find(spec.name);
    ParameterLookup* lookup = lookup_of(spec.name);
    if (!source) {
      if (lookup != nullptr) record_default(*lookup, spec);
      return std::nullopt;
    }
    const std::string context =
        fmt::format("component '{}' ({}): parameter '{}'", component_, type_, spec.name);
    ParameterValue value;
    switch (spec.kind) {
      case ParameterKind::kReal:
        value.real = real_value(*source, spec, context);
        break;
      case ParameterKind::kInteger: {
        require_scalar(*source, context, "an integer");
        const Quantity q = loader_.evaluate(*source, context);
        const std::string problem = q.dimension.dimensionless()
                                        ? integer_problem(q.value)
                                        : fmt::format("it has dimension {}", q.dimension.name());
        if (!problem.empty()) {
          value_error(*source, fmt::format("{}: expected an integer, got '{}': {}", context,
                                           shown(source->text), problem));
        }
        value.integer = static_cast<long long>(q.value);
        break;
      }
      case ParameterKind::kBoolean:
        if (source->text == "true" || source->text == "yes" || source->text == "on") {
          value.boolean = true;
        } else if (source->text == "false" || source->text == "no" || source->text == "off") {
          value.boolean = false;
        } else {
          value_error(*source, fmt::format("{}: expected true or false, got '{}'", context,
                                           shown(source->text)));
        }
        break;
      case ParameterKind::kChoice:
      case ParameterKind::kText:
        value.text = source->text;
        if (value.text.size() > 1 && value.text[0] == '$') {
          const std::optional<std::string> word = loader_.parameters_.word(value.text.substr(1));
          if (!word) {
            value_error(*source, fmt::format("{}: '{}' does not name a parameter holding a word",
                                             context, shown(source->text)));
          }
          value.text = *word;
        }
        break;
      case ParameterKind::kRealList:
        value.list = list_value(*source, spec, context);
        break;
    }
    if (lookup != nullptr) {
      lookup->found = true;
      lookup->text = source->text;
      lookup->unit = spec.unit;
      if (spec.kind == ParameterKind::kReal)
        lookup->value = Quantity{value.real, parse_unit(spec.unit).dimension};
      if (spec.kind == ParameterKind::kInteger)
        lookup->value = Quantity{static_cast<double>(value.integer), {}};
    }
    return value;
  }

  const Fluid& fluid() const override { return model_.fluid; }

  std::string resolve_path(const std::string& text) const override {
    const std::filesystem::path path(text);
    if (path.is_absolute()) return text;
    return (std::filesystem::path(loader_.file_).parent_path() / path).lexically_normal().string();
  }

  [[noreturn]] void fail(const std::string& parameter, const std::string& message) override {
    SourceLocation where = loader_.where(entry_);
    if (!parameter.empty()) {
      const std::string text = fmt::format("component '{}' ({}): parameter '{}': {}", component_,
                                           type_, parameter, message);
      if (std::optional<ValueSource> source = find(parameter)) value_error(*source, text);
      throw ModelError(where, text);
    }
    throw ModelError(where, fmt::format("component '{}' ({}): {}", component_, type_, message));
  }

 private:
  std::optional<ValueSource> find(const std::string& name) const {
    const std::string key = component_ + "." + name;
    auto override_entry = loader_.context_.component_overrides.find(key);
    if (override_entry != loader_.context_.component_overrides.end()) {
      loader_.context_.consumed_overrides.insert(key);
      return override_entry->second;
    }
    const YAML::Node node = entry_[name];
    if (!node) return std::nullopt;
    return loader_.value_source(node);
  }

  // What load_model_with_lookups() asks about this component's parameter `name`, if anything.
  ParameterLookup* lookup_of(const std::string& name) const {
    if (loader_.context_.lookups == nullptr) return nullptr;
    const auto found = loader_.context_.lookups->find(component_ + "." + name);
    return found == loader_.context_.lookups->end() ? nullptr : &found->second;
  }

  // A parameter the netlist does not give: its default, when it is a number.
  void record_default(ParameterLookup& lookup, const ParameterSpec& spec) const {
    lookup.found = true;
    lookup.text = spec.default_text;
    lookup.unit = spec.unit;
    const Dimension dimension = parse_unit(spec.unit).dimension;
    if (spec.kind == ParameterKind::kReal && !spec.fluid_key.empty()) {
      if (const std::optional<double> value = model_.fluid.get(spec.fluid_key))
        lookup.value = Quantity{*value, dimension};
    } else if (spec.kind == ParameterKind::kReal || spec.kind == ParameterKind::kInteger) {
      try {
        lookup.value = Quantity{parse_value_as(spec.default_text, spec.unit), dimension};
      } catch (const UnitError&) {
        // A default that is not a plain value: no number to report.
      }
    }
  }

  // An error about a value: located at it, and naming the --set values it depends on.
  [[noreturn]] void value_error(const ValueSource& source, const std::string& message) const {
    throw ModelError(source.where, message + loader_.parameters_.override_note(source.text));
  }

  double real_value(const ValueSource& source, const ParameterSpec& spec,
                    const std::string& context) {
    require_scalar(source, context,
                   fmt::format("a value in {}", spec.unit.empty() ? "1" : spec.unit));
    return loader_.value_in_unit(source, context, spec.unit);
  }

  // A list or map where one value belongs is an error here, not an empty expression.
  static void require_scalar(const ValueSource& source, const std::string& context,
                             const std::string& expected) {
    if (!source.from_override && !source.node.IsScalar()) {
      throw ModelError(source.where, fmt::format("{}: expected {}", context, expected));
    }
  }

  std::vector<double> list_value(const ValueSource& source, const ParameterSpec& spec,
                                 const std::string& context) {
    YAML::Node list = source.node;
    if (source.from_override) {
      // A --set list is written as in the netlist: "[0, 1 s, 2 s]".
      // reset(), not =: an assignment would write into the node `list` refers to.
      try {
        list.reset(YAML::Load(source.text));
      } catch (const YAML::Exception&) {
        list.reset();
      }
    }
    if (!list.IsSequence()) {
      throw ModelError(source.where,
                       fmt::format("{}: expected a list of values in {}, e.g. [1, 2, 3]", context,
                                   spec.unit.empty() ? "1" : spec.unit));
    }
    std::vector<double> values;
    for (const YAML::Node& element : list) {
      // Elements of a --set list have no location of their own: report the --set.
      ValueSource element_source =
          source.from_override
              ? ValueSource{element.IsScalar() ? element.Scalar() : "", source.where, element, true}
              : loader_.value_source(element);
      if (!element.IsScalar()) {
        throw ModelError(element_source.where,
                         fmt::format("{}: list elements must be values", context));
      }
      values.push_back(real_value(element_source, spec, context));
    }
    return values;
  }

  Loader& loader_;
  const Model& model_;
  std::string component_;
  std::string type_;
  YAML::Node entry_;
};

void Loader::load_components(const YAML::Node& node, Model& model) {
  if (!node.IsMap()) fail(node, "'components:' must be a map of name: {type: ..., parameters}");
  check_map_keys(node, "components");
  for (auto it = node.begin(); it != node.end(); ++it) {
    stop_if_interrupted(file_);
    const std::string name = it->first.Scalar();
    if (!is_identifier(name)) {
      fail(it->first, fmt::format("'{}' is not a valid component name (letters, digits, _)", name));
    }
    const YAML::Node entry = it->second;
    if (!entry.IsMap())
      fail(entry, fmt::format("component '{}' must be a map with a 'type:'", name));
    check_map_keys(entry, fmt::format("component '{}'", name));
    if (entry["subsystem"]) {
      instantiate_subsystem(name, it->first, entry);
    } else {
      load_component(name, it->first, entry, model);
    }
  }
}

void Loader::load_component(const std::string& name, const YAML::Node& name_node,
                            const YAML::Node& entry, Model& model) {
  const YAML::Node type_node = entry["type"];
  if (!type_node || !type_node.IsScalar()) {
    fail(entry, fmt::format("component '{}' has no 'type:' (see `hpsim list`) nor "
                            "'subsystem:' (a netlist file)",
                            name));
  }
  const std::string type_name = type_node.Scalar();
  const ComponentType* type = Registry::instance().find(type_name);
  if (type == nullptr) {
    std::vector<std::string> types;
    for (const ComponentType* known : Registry::instance().all()) types.push_back(known->name);
    const std::string suggestion = did_you_mean(type_name, types);
    fail(type_node,
         fmt::format("component '{}': unknown component type '{}'{}", name, type_name,
                     suggestion.empty() ? " (not in the registry: is its plugin loaded? See `hpsim "
                                          "list`, and `plugins:` in the netlist)"
                                        : suggestion));
  }
  const std::string qualified = prefix_ + name;
  NetlistParameterReader reader(*this, model, qualified, type_name, entry);
  ComponentInstance instance{qualified, type, nullptr, where(name_node), {}};
  try {
    instance.component = construct_component(*type, reader);
  } catch (const ModelError& error) {
    // A misspelt parameter first shows up as a missing required one: name it too. (Only
    // then: which parameters exist can depend on others, a valve's `law` for one.)
    const bool missing = error.message().find("missing required parameter") != std::string::npos;
    throw ModelError(error.where(),
                     error.message() + (missing ? unknown_parameters_note(entry, *type) : ""));
  } catch (const InterruptedError&) {
    throw;
  } catch (const std::exception& error) {
    fail(entry, fmt::format("component '{}' ({}): {}", name, type_name, error.what()));
  }
  const Declaration& declaration = instance.component->declaration();
  std::vector<std::string> known;
  for (const auto& spec : declaration.parameters) known.push_back(spec.name);
  for (auto key = entry.begin(); key != entry.end(); ++key) {
    const std::string parameter = key->first.Scalar();
    if (parameter == "type") continue;
    if (declaration.find_parameter(parameter) < 0) {
      fail(key->first,
           fmt::format("component '{}' ({}): unknown parameter '{}'{} (parameters: {})", name,
                       type_name, parameter, did_you_mean(parameter, known), join(known)));
    }
  }
  scope_.components[name] = static_cast<int>(model.components.size());
  if (!declaration.observed_inputs.empty())
    observing_components_.emplace_back(static_cast<int>(model.components.size()), entry);
  model.components.push_back(std::move(instance));
}

std::string Loader::unknown_parameters_note(const YAML::Node& entry, const ComponentType& type) {
  const Declaration declaration = declaration_of(type);
  std::vector<std::string> unknown;
  for (auto key = entry.begin(); key != entry.end(); ++key) {
    const std::string parameter = key->first.Scalar();
    if (parameter != "type" && declaration.find_parameter(parameter) < 0) {
      unknown.push_back(fmt::format("'{}' at {}", parameter, where(key->first).to_string()));
    }
  }
  if (unknown.empty()) return "";
  std::vector<std::string> known;
  for (const auto& spec : declaration.parameters) known.push_back(spec.name);
  return fmt::format(" (unknown parameters: {}; {} has: {})", join(unknown), type.name,
                     join(known));
}

}  // namespace hpsim::netlist_detail
