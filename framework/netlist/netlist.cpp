#include "framework/netlist/netlist.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>
#include <regex>
#include <set>
#include <sstream>
#include <utility>

#include "framework/core/describe.hpp"
#include "framework/core/expression.hpp"
#include "framework/core/interruption.hpp"
#include "framework/core/plugin.hpp"
#include "framework/core/units.hpp"
#include "framework/core/yaml_text.hpp"

namespace hpsim {

namespace {

const std::set<std::string> kTopLevelKeys = {
    "model",      "description", "plugins", "include_parameters", "parameters", "fluid",
    "components", "connections", "outputs", "simulation",         "trim"};

SourceLocation location_of(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return SourceLocation{file, 0, 0};
  return SourceLocation{file, mark.line + 1, mark.column + 1};
}

// The location of the character `offset` into a scalar that starts at `where`.
SourceLocation at_offset(SourceLocation where, std::size_t offset) {
  if (where.line > 0) where.column += static_cast<int>(offset);
  return where;
}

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

// A value's text as messages show it: a generated or mistaken value can be megabytes.
std::string shown(const std::string& text) {
  constexpr std::size_t kShownCharacters = 120;
  if (text.size() <= kShownCharacters) return text;
  return fmt::format("{}... ({} characters)", text.substr(0, kShownCharacters), text.size());
}

// "a -> b -> c -> d -> [N more] -> w -> x -> y -> z": a long chain shows its ends only.
std::string chain_text(const std::vector<std::string>& links,
                       const std::string& separator = " -> ") {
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

// "top.a.a.a.[250 more].a.a.a.a": the name of a deeply nested instance.
std::string shown_instance(const std::string& qualified) {
  std::vector<std::string> parts;
  std::stringstream names(qualified);
  for (std::string part; std::getline(names, part, '.');) parts.push_back(part);
  return chain_text(parts, ".");
}

// Every integer up to 2^53 has an exact double; past that a "whole" value is an accident
// of rounding, and beyond 2^63 its conversion to an integer is undefined.
constexpr double kLargestExactInteger = 9007199254740992.0;

// Why `value` is not an integer, or "" when it is one.
std::string integer_problem(double value) {
  if (value != std::floor(value)) return fmt::format("{:g} is not a whole number", value);
  if (std::fabs(value) > kLargestExactInteger) {
    return fmt::format("{:g} is beyond the largest integer that is exact ({:.0f})", value,
                       kLargestExactInteger);
  }
  return "";
}

// SIGINT and SIGTERM stop a load between two items; polled for each parameter, component,
// subsystem, net and output, so that a huge netlist stops within a fraction of a second.
void stop_if_interrupted(const std::string& file) {
  if (interruption_signal() != 0) throw_if_interrupted("while loading " + file);
}

// A file as the file system resolves it (links, ".."), or `path` as given when that fails.
std::string file_identity(const std::string& path) {
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
  return error ? path : resolved.string();
}

// Subsystem files nested deeper than this are refused; a real model needs a handful of
// levels, and each level takes call stack.
constexpr std::size_t kMaxSubsystemNesting = 256;
// Enclosing subsystems that an error inside a deep nesting names, at each end.
constexpr std::size_t kShownEnclosingSubsystems = 4;

// Text and location of a value, from the netlist or from --set.
struct ValueSource {
  std::string text;
  SourceLocation where;
  YAML::Node node;             // the netlist node; unused for --set values
  bool from_override = false;  // given by --set: `node` is meaningless

  ValueSource() = default;
  ValueSource(std::string value_text, SourceLocation location, YAML::Node value_node = {},
              bool overridden = false)
      : text(std::move(value_text)),
        where(std::move(location)),
        node(std::move(value_node)),
        from_override(overridden) {}
  ValueSource(const ValueSource&) = default;
  // Assigning a YAML::Node writes through it into the document it belongs to (yaml-cpp's
  // nodes are references), and a parsed file serves every instance of a subsystem: so
  // assignment rebinds the handle instead.
  ValueSource& operator=(const ValueSource& other) {
    text = other.text;
    where = other.where;
    node.reset(other.node);
    from_override = other.from_override;
    return *this;
  }
};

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

class Loader;

// The names a netlist file resolves, and what a subsystem file shows the file that
// instantiates it: its ports and its named outputs.
struct Scope {
  std::map<std::string, int> components;                     // local name -> model index
  std::map<std::string, std::unique_ptr<Scope>> subsystems;  // instance name -> its scope
  std::map<std::string, std::vector<PortRef>> ports;         // a subsystem's external ports
  std::map<std::string, Output> outputs;                     // a subsystem's named outputs
  std::string file;
};

// Shared by the loaders of a model and of all its subsystem files.
// A YAML file as the loader keeps it: its document, and its lines, to see whether a scalar
// was quoted.
struct ParsedFile {
  YAML::Node root;
  std::shared_ptr<const std::vector<std::string>> lines;
};

std::shared_ptr<const std::vector<std::string>> lines_of(const std::string& text) {
  auto lines = std::make_shared<std::vector<std::string>>();
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines->push_back(line);
  return lines;
}

struct LoadContext {
  const LoadOptions& options;
  Model& model;
  std::map<std::string, ValueSource> component_overrides;  // qualified "a.b.mass" -> text
  std::set<std::string> consumed_overrides;
  std::vector<std::string> file_stack;       // subsystem files being loaded, for messages
  std::vector<std::string> canonical_stack;  // the same files resolved, to catch cycles
  // Nesting level of the innermost subsystem an error came from (0: none yet): how many
  // enclosing subsystems its message can name.
  std::size_t failed_level = 0;
  // Parameter and subsystem files parsed so far, by resolved path: a truck's eight corners
  // read their subsystems' files once, not once per instance.
  std::map<std::string, ParsedFile> parsed_files;
  // load_model_with_lookups(): the names asked for, filled in as the load meets them.
  std::map<std::string, ParameterLookup>* lookups = nullptr;
};

// A parameter value a subsystem instance gives: a quantity, or a word for a choice
// parameter ("filtered_noise", "C").
struct InstanceValue {
  std::string name;
  std::optional<Quantity> quantity;
  std::string word;
  SourceLocation where;
};

// True for a bare word that is neither a unit, a function nor a constant: the value of
// a choice or text parameter, passed through model parameters as `$name`.
bool is_word(const std::string& text) {
  static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  return std::regex_match(text, identifier) && !find_unit_symbol(text) && text != "pi" &&
         text != "g_n";
}

class ModelParameters {
 public:
  struct Entry {
    ValueSource source;
    std::optional<Quantity> value;
    bool evaluating = false;
  };

  explicit ModelParameters(Loader& loader) : loader_(loader) {}
  void add(const std::string& name, ValueSource source) {
    if (entries_.count(name) == 0) declared_.push_back(name);
    entries_[name] = Entry{std::move(source), std::nullopt, false};
    words_.clear();
  }
  bool contains(const std::string& name) const { return entries_.count(name) != 0; }
  const std::vector<std::string>& names() const { return declared_; }
  // The word a parameter stands for (directly or through `$other`), if it is one.
  std::optional<std::string> word(const std::string& name) const;
  void set_word(const std::string& name, const std::string& word, const SourceLocation& where) {
    Entry& target = entries_.at(name);
    target.source = ValueSource{word, where, {}, true};
    target.value.reset();
    words_.clear();
  }
  // A value given from outside the file (a subsystem instance's parameter).
  void set_value(const std::string& name, const Quantity& value, const SourceLocation& where) {
    Entry& target = entries_.at(name);
    target.value = value;
    target.source.where = where;
    target.source.text = "(given by the instance)";
    words_.clear();
  }
  // For changing an entry: what word() remembered is forgotten.
  Entry& entry(const std::string& name) {
    words_.clear();
    return entries_.at(name);
  }
  // The value of parameter `name`, evaluating it (and what it refers to) when needed.
  std::optional<Quantity> get(std::string_view name);
  // Evaluates every parameter, so that an error in one no component uses (or in its
  // --set override) is still reported.
  void evaluate_all();
  // " (with --set a=...)" when `text` depends, directly or through other parameters,
  // on a value given by --set: an error located in the netlist then names its cause.
  std::string override_note(const std::string& text) const;

 private:
  Loader& loader_;
  std::map<std::string, Entry, std::less<>> entries_;
  // Evaluates `name` after the parameters it refers to, with an explicit stack rather than
  // recursion: a chain of thousands of parameters must not overflow the call stack.
  void evaluate_in_order(const std::string& name);
  [[noreturn]] void fail_cycle(const std::string& name) const;

  std::vector<std::string> declared_;    // names in netlist order, to report errors in it
  std::vector<std::string> evaluating_;  // the chain being evaluated, to report cycles
  mutable std::map<std::string, std::optional<std::string>> words_;  // word() of each name
};

class Loader {
 public:
  Loader(std::string file, std::shared_ptr<const std::vector<std::string>> lines,
         LoadContext& context, std::string prefix)
      : file_(std::move(file)),
        options_(context.options),
        context_(context),
        prefix_(std::move(prefix)),
        lines_(std::move(lines)),
        parameters_(*this) {
    scope_.file = file_;
  }

  // The top-level netlist: fills the context's model.
  void load(const YAML::Node& root);
  // A subsystem file, with the parameter values its instance gives (evaluated in the
  // instantiating file) located at `instance`.
  void load_subsystem(const YAML::Node& root, const std::vector<InstanceValue>& instance_values,
                      const SourceLocation& instance);
  Scope take_scope() { return std::move(scope_); }
  Quantity evaluate(const ValueSource& source, const std::string& context);
  // The value of `source` in SI, checked to have the dimension of `unit`; a plain number
  // ("5") is taken as SI already.
  double value_in_unit(const ValueSource& source, const std::string& context,
                       const std::string& unit);
  SourceLocation where(const YAML::Node& node) const { return location_of(file_, node); }
  // The file at `path`, read and parsed the first time it is asked for (`context_text`
  // is added to a parse error's message), then kept for the rest of the load.
  const ParsedFile& parsed_file(const std::string& path, const std::string& what,
                                const SourceLocation& named_at, const std::string& context_text);
  // A scalar's text and the location of its first character: inside the quotes of a
  // quoted scalar, so that columns of errors within the text land on the right
  // character (escape sequences in double quotes can still shift them).
  ValueSource value_source(const YAML::Node& node) const;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    throw ModelError(where(node), message);
  }

 private:
  friend class NetlistParameterReader;

  void check_map_keys(const YAML::Node& map, const std::string& what);
  void load_plugins(const YAML::Node& node);
  void include_parameters(const YAML::Node& node);
  void load_parameters(const YAML::Node& node);
  void apply_parameter_overrides();
  // Fills the lookups (load_model_with_lookups) that name a parameter of this file: "ms" at
  // the top level, "damper.piston_diameter" in the subsystem instance `damper`.
  void record_parameter_lookups();
  void load_fluid(const YAML::Node& node, Model& model);
  void load_body(const YAML::Node& root);
  void load_components(const YAML::Node& node, Model& model);
  void instantiate_subsystem(const std::string& name, const YAML::Node& key,
                             const YAML::Node& entry);
  // "\n  in subsystem 'a.b' (file) instantiated at ...", the line an error from inside the
  // subsystem at nesting `level` gets; "" when a deep nesting leaves it out.
  std::string enclosing_subsystem_line(std::size_t level, const std::string& qualified,
                                       const std::string& child_file, const YAML::Node& key);
  void load_ports(const YAML::Node& node);
  void merge_nets_across_files(Model& model);
  void check_overrides_consumed(const Model& model);
  // `role` names the reference in errors: "output 'az'" when empty.
  Output component_output(const std::string& name, int component, const std::string& item,
                          const YAML::Node& target, const std::string& role = "") const;
  Output resolve_output(const std::string& name, const YAML::Node& target,
                        const std::string& role = "") const;
  // "" or a note naming the keys of a component's entry that its type does not declare.
  std::string unknown_parameters_note(const YAML::Node& entry, const ComponentType& type);
  void load_connections(const YAML::Node& node, Model& model);
  void check_signal_inputs(const Model& model);
  void check_unavailable_driver(const Model& model, const Net& net);
  // Resolves what each sampled component of this file observes (Builder::observed_input).
  void resolve_observed_inputs(Model& model);
  void load_outputs(const YAML::Node& node, Model& model);
  // A `trim:` section: its unknowns (parameters of this file or of its components) and its
  // targets, added to model.trim.
  void load_trim(const YAML::Node& node, Model& model);
  TrimUnknown trim_unknown(const YAML::Node& entry, const Model& model);
  void load_simulation(const YAML::Node& node, Model& model);
  // The ports a reference names: one component port, or all the ports behind a
  // subsystem's external port (`direct` is then false).
  std::vector<PortRef> resolve_ports(const YAML::Node& node, const Model& model, bool& direct);
  double real_setting(const YAML::Node& node, const std::string& key, const std::string& unit);
  // A whole-number setting, at least `lowest`.
  long long integer_setting(const YAML::Node& node, const std::string& key, long long lowest);
  // Where errors about --t-end are located.
  SourceLocation t_end_option() const {
    return SourceLocation{fmt::format("--t-end {:g} s", *options_.t_end), 0, 0};
  }
  // Refuses settings that would write more rows than settings.max_rows.
  void check_row_count(const YAML::Node& node, const SimulationSettings& settings);

  std::string file_;
  const LoadOptions& options_;
  LoadContext& context_;
  std::string prefix_;  // qualifies this file's names: "" or "front_left.damper."
  std::shared_ptr<const std::vector<std::string>> lines_;  // to see whether a scalar is quoted
  ModelParameters parameters_;
  Scope scope_;
  // Components of this file with observed inputs, and their netlist entries.
  std::vector<std::pair<int, YAML::Node>> observing_components_;
};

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

ValueSource Loader::value_source(const YAML::Node& node) const {
  ValueSource source{node.IsScalar() ? node.Scalar() : "", where(node), node};
  const int line = source.where.line - 1;
  const int column = source.where.column - 1;
  const std::vector<std::string>& lines = *lines_;
  if (line >= 0 && line < static_cast<int>(lines.size()) &&
      column < static_cast<int>(lines[line].size())) {
    const char first = lines[line][column];
    if (first == '"' || first == '\'') source.where.column += 1;
  }
  return source;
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
        const std::string problem =
            q.dimension.dimensionless()
                ? integer_problem(q.value)
                : fmt::format("it has dimension {}", q.dimension.to_string());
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

void Loader::check_map_keys(const YAML::Node& map, const std::string& what) {
  std::map<std::string, SourceLocation> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) fail(it->first, fmt::format("{}: keys must be names", what));
    const std::string key = it->first.Scalar();
    auto [previous, inserted] = seen.emplace(key, where(it->first));
    if (!inserted) {
      fail(it->first, fmt::format("{}: duplicate name '{}' (first defined at {})", what, key,
                                  previous->second.to_string()));
    }
  }
}

void Loader::load(const YAML::Node& root) {
  if (!root.IsMap())
    fail(root, "a netlist must be a YAML map with 'components:' and 'connections:'");
  check_map_keys(root, "netlist");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (kTopLevelKeys.count(key) == 0) {
      fail(it->first,
           fmt::format("unknown top-level key '{}' (expected one of: model, description, "
                       "plugins, include_parameters, parameters, fluid, components, "
                       "connections, outputs, simulation, trim)",
                       key));
    }
  }
  Model& model = context_.model;
  model.file = file_;
  model.name = root["model"] ? root["model"].as<std::string>()
                             : std::filesystem::path(file_).stem().string();
  load_plugins(root["plugins"]);
  include_parameters(root["include_parameters"]);
  load_parameters(root["parameters"]);
  apply_parameter_overrides();
  parameters_.evaluate_all();
  record_parameter_lookups();
  load_fluid(root["fluid"], model);
  if (!root["components"]) fail(root, "the netlist has no 'components:' section");
  load_components(root["components"], model);
  load_connections(root["connections"], model);
  resolve_observed_inputs(model);
  merge_nets_across_files(model);
  check_overrides_consumed(model);
  check_signal_inputs(model);
  load_outputs(root["outputs"], model);
  load_trim(root["trim"], model);
  load_simulation(root["simulation"], model);
}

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
      throw ModelError(value.where,
                       fmt::format("subsystem '{}' has no parameter '{}' (parameters: {})",
                                   prefix_.substr(0, prefix_.size() - 1), value.name,
                                   join(parameters_.names())));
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
  if (!root["components"]) fail(root, "the subsystem has no 'components:' section");
  load_components(root["components"], context_.model);
  load_connections(root["connections"], context_.model);
  resolve_observed_inputs(context_.model);
  load_ports(root["ports"]);
  if (const YAML::Node outputs = root["outputs"]) {
    if (!outputs.IsMap())
      fail(outputs, "a subsystem's 'outputs:' must be a map {name: component.item}");
    check_map_keys(outputs, "outputs");
    for (auto it = outputs.begin(); it != outputs.end(); ++it) {
      const std::string name = it->first.Scalar();
      scope_.outputs.emplace(name, resolve_output(name, it->second));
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
    const YAML::Node included =
        parsed_file(path.string(), "parameter", where(entry), std::string()).root;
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
      parameters_.add(name, ValueSource{it->second.Scalar(), location_of(path.string(), it->second),
                                        it->second});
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
      parameters_.add(name, value_source(it->second));
    }
  }
}

void Loader::apply_parameter_overrides() {
  for (const auto& [name, text] : options_.overrides) {
    const SourceLocation where{fmt::format("--set {}={}", name, text), 0, 0};
    if (name.find('.') == std::string::npos) {
      if (!parameters_.contains(name)) {
        throw ModelError(where, fmt::format("the model has no parameter '{}' (to set a component "
                                            "parameter, write component.parameter=value)",
                                            name));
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

void Loader::load_fluid(const YAML::Node& node, Model& model) {
  if (!node) return;
  if (!node.IsMap()) fail(node, "'fluid:' must be a map, e.g. {density: 850 kg/m^3}");
  check_map_keys(node, "fluid");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    const Fluid::Key* known = nullptr;
    std::vector<std::string> names;
    for (const Fluid::Key& candidate : Fluid::keys()) {
      names.emplace_back(candidate.name);
      if (candidate.name == key) known = &candidate;
    }
    if (known == nullptr) {
      fail(it->first, fmt::format("unknown fluid property '{}' (known: {})", key, join(names)));
    }
    if (!it->second.IsScalar()) fail(it->second, fmt::format("fluid '{}' must be a value", key));
    const ValueSource source = value_source(it->second);
    const std::string context = fmt::format("fluid '{}'", key);
    const double value = value_in_unit(source, context, std::string(known->unit));
    const bool above_lower = known->lower_closed ? value >= known->lower : value > known->lower;
    const bool below_upper = value <= known->upper;
    if (!above_lower || !below_upper) {
      // Most properties have an upper limit only to keep the arithmetic finite: it is
      // named when it is the one passed.
      const std::string range =
          known->upper < 1e299 || !below_upper
              ? fmt::format("in {}{:g}, {:g}]", known->lower_closed ? "[" : "(", known->lower,
                            known->upper)
              : fmt::format("> {:g}", known->lower);
      const std::string unit = known->unit == "1" ? "" : fmt::format(" {}", known->unit);
      throw ModelError(source.where,
                       fmt::format("{}: {:g}{} is out of range: must be {}{}", context, value, unit,
                                   range, parameters_.override_note(source.text)));
    }
    model.fluid.set(key, value);
  }
}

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
      continue;
    }
    const YAML::Node type_node = entry["type"];
    if (!type_node || !type_node.IsScalar()) {
      fail(entry, fmt::format("component '{}' has no 'type:' (see `hpsim list`) nor "
                              "'subsystem:' (a netlist file)",
                              name));
    }
    const std::string type_name = type_node.Scalar();
    const ComponentType* type = Registry::instance().find(type_name);
    if (type == nullptr) {
      fail(type_node, fmt::format("component '{}': unknown component type '{}' (see `hpsim list`)",
                                  name, type_name));
    }
    const std::string qualified = prefix_ + name;
    NetlistParameterReader reader(*this, model, qualified, type_name, entry);
    ComponentInstance instance{qualified, type, nullptr, where(it->first), {}};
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
        fail(key->first, fmt::format("component '{}' ({}): unknown parameter '{}' (parameters: {})",
                                     name, type_name, parameter, join(known)));
      }
    }
    scope_.components[name] = static_cast<int>(model.components.size());
    if (!declaration.observed_inputs.empty())
      observing_components_.emplace_back(static_cast<int>(model.components.size()), entry);
    model.components.push_back(std::move(instance));
  }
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
  const std::filesystem::path path = std::filesystem::path(file_).parent_path() / relative;
  const std::string child_file = path.lexically_normal().string();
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
    throw ModelError(
        source.where,
        fmt::format("component '{}' ({}) has no parameter '{}' (parameters: {})", component,
                    model.components[index].type->name, parameter, join(known)));
  }
}

std::vector<PortRef> Loader::resolve_ports(const YAML::Node& node, const Model& model,
                                           bool& direct) {
  if (!node.IsScalar()) fail(node, "expected a port reference 'component.port'");
  const std::string text = node.Scalar();
  const std::size_t dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
    fail(node, fmt::format("'{}' is not a port reference of the form 'component.port'", text));
  }
  const std::string component = text.substr(0, dot);
  const std::string port = text.substr(dot + 1);
  if (auto sub = scope_.subsystems.find(component); sub != scope_.subsystems.end()) {
    direct = false;
    auto found = sub->second->ports.find(port);
    if (found == sub->second->ports.end()) {
      std::vector<std::string> ports;
      for (const auto& [name, refs] : sub->second->ports) ports.push_back(name);
      fail(node, fmt::format("subsystem '{}' ({}) has no port '{}' (ports: {})", component,
                             sub->second->file, port, join(ports)));
    }
    return found->second;
  }
  auto local = scope_.components.find(component);
  if (local == scope_.components.end()) {
    fail(node, fmt::format("unknown component '{}' in '{}'", component, text));
  }
  direct = true;
  const int index = local->second;
  const Declaration& declaration = model.components[index].component->declaration();
  const int port_index = declaration.find_port(port);
  if (port_index < 0) {
    std::vector<std::string> ports;
    for (const auto& spec : declaration.ports) ports.push_back(spec.name);
    fail(node, fmt::format("component '{}' ({}) has no port '{}' (ports: {})", component,
                           model.components[index].type->name, port, join(ports)));
  }
  return {PortRef{index, port_index}};
}

void Loader::load_connections(const YAML::Node& node, Model& model) {
  if (!node) return;
  if (!node.IsSequence()) fail(node, "'connections:' must be a list of nets, e.g. - [a.p, b.p]");
  std::map<std::pair<int, int>, std::pair<SourceLocation, std::size_t>> used;  // -> where, net
  for (const YAML::Node& net_node : node) {
    stop_if_interrupted(file_);
    if (!net_node.IsSequence() || net_node.size() < 2) {
      fail(net_node, "a net must be a list of at least two ports, e.g. [orifice.b, volume.a]");
    }
    Net net;
    net.location = where(net_node);
    const PortSpec* first = nullptr;
    std::string first_name;
    const PortSpec* imposer = nullptr;
    std::string imposer_name;
    const PortSpec* driver = nullptr;
    std::string driver_name;
    for (const YAML::Node& port_node : net_node) {
      bool direct = true;
      for (const PortRef& ref : resolve_ports(port_node, model, direct)) {
        const std::string name = model.port_name(ref);
        // A subsystem's port may already be in one of its own nets: the nets merge (see
        // merge_nets_across_files). Only a port this file names twice is an error.
        if (direct) {
          auto [previous, inserted] =
              used.emplace(std::make_pair(ref.component, ref.port),
                           std::make_pair(where(port_node), model.nets.size()));
          if (!inserted && previous->second.second == model.nets.size()) {
            fail(port_node, fmt::format("port '{}' is listed twice in one net (also at {})", name,
                                        previous->second.first.to_string()));
          }
          if (!inserted) {
            fail(port_node, fmt::format("port '{}' is used in two nets (also at {}); list all its "
                                        "connections in one net",
                                        name, previous->second.first.to_string()));
          }
        }
        const PortSpec& spec =
            model.components[ref.component].component->declaration().ports[ref.port];
        if (first == nullptr) {
          first = &spec;
          first_name = name;
        } else if (first->domain != spec.domain) {
          fail(port_node, fmt::format("domain mismatch: '{}' is {} but '{}' is {}", name,
                                      domain_info(spec.domain).name, first_name,
                                      domain_info(first->domain).name));
        }
        if (spec.imposes_across) {
          if (imposer != nullptr) {
            fail(port_node, fmt::format("two components impose the {} of one net: '{}' and '{}'",
                                        domain_info(spec.domain).across_name, imposer_name, name));
          }
          imposer = &spec;
          imposer_name = name;
        }
        if (spec.direction == PortDirection::kOutput) {
          if (driver != nullptr) {
            fail(port_node,
                 fmt::format("signal net has two drivers: '{}' and '{}'", driver_name, name));
          }
          driver = &spec;
          driver_name = name;
        }
        net.ports.push_back(ref);
      }
    }
    if (first == nullptr) continue;  // only unused subsystem ports (`port: ~`)
    if (first->domain == Domain::kSignal && driver == nullptr) {
      fail(net_node, fmt::format("signal net of '{}' has no driver (no output port)", first_name));
    }
    model.nets.push_back(std::move(net));
  }
}

void Loader::merge_nets_across_files(Model& model) {
  // Nets that share a port (a subsystem's port connected inside and outside it) are
  // one net: union-find over the nets, by port.
  std::vector<int> parent(model.nets.size());
  std::iota(parent.begin(), parent.end(), 0);
  // Iterative, with path compression: a chain of subsystems links their nets one after
  // another into a tree as deep as the chain, which a recursive find would follow on the
  // call stack.
  const auto root = [&](int n) {
    int top = n;
    while (parent[top] != top) top = parent[top];
    while (parent[n] != top) n = std::exchange(parent[n], top);
    return top;
  };
  std::map<std::pair<int, int>, int> net_of_port;
  for (std::size_t n = 0; n < model.nets.size(); ++n) {
    for (const PortRef& ref : model.nets[n].ports) {
      auto [found, inserted] = net_of_port.emplace(std::make_pair(ref.component, ref.port), n);
      if (!inserted) parent[root(static_cast<int>(n))] = root(found->second);
    }
  }
  std::map<int, Net> merged;
  std::vector<int> order;
  for (std::size_t n = 0; n < model.nets.size(); ++n) {
    const int r = root(static_cast<int>(n));
    auto [target, inserted] = merged.emplace(r, Net{{}, model.nets[n].location});
    if (inserted) order.push_back(r);
    for (const PortRef& ref : model.nets[n].ports) {
      if (std::find_if(target->second.ports.begin(), target->second.ports.end(),
                       [&](const PortRef& p) {
                         return p.component == ref.component && p.port == ref.port;
                       }) == target->second.ports.end()) {
        target->second.ports.push_back(ref);
      }
    }
  }
  if (order.size() == model.nets.size()) return;
  std::vector<Net> nets;
  for (int r : order) {
    Net& net = merged[r];
    // The rules each file checked on its nets, again on the merged ones.
    int imposers = 0, drivers = 0;
    std::string names;
    for (const PortRef& ref : net.ports) {
      const PortSpec& spec =
          model.components[ref.component].component->declaration().ports[ref.port];
      const PortSpec& first = model.components[net.ports[0].component]
                                  .component->declaration()
                                  .ports[net.ports[0].port];
      names += (names.empty() ? "" : ", ") + model.port_name(ref);
      if (spec.domain != first.domain) {
        throw ModelError(net.location,
                         fmt::format("domain mismatch in the net of '{}' and '{}'",
                                     model.port_name(net.ports[0]), model.port_name(ref)));
      }
      imposers += spec.imposes_across ? 1 : 0;
      drivers += spec.direction == PortDirection::kOutput ? 1 : 0;
    }
    if (imposers > 1) {
      throw ModelError(net.location,
                       fmt::format("two components impose the value of one net: {}", names));
    }
    if (drivers > 1)
      throw ModelError(net.location, fmt::format("signal net has two drivers: {}", names));
    nets.push_back(std::move(net));
  }
  model.nets = std::move(nets);
}

void Loader::check_signal_inputs(const Model& model) {
  std::set<std::pair<int, int>> connected;
  for (const Net& net : model.nets) {
    for (const PortRef& ref : net.ports) connected.emplace(ref.component, ref.port);
    check_unavailable_driver(model, net);
  }
  for (std::size_t c = 0; c < model.components.size(); ++c) {
    const auto& ports = model.components[c].component->declaration().ports;
    for (std::size_t p = 0; p < ports.size(); ++p) {
      if (ports[p].direction != PortDirection::kInput || ports[p].optional) continue;
      if (connected.count({static_cast<int>(c), static_cast<int>(p)}) == 0) {
        throw ModelError(model.components[c].location,
                         fmt::format("signal input '{}.{}' has no driver: connect it to a signal "
                                     "output",
                                     model.components[c].name, ports[p].name));
      }
    }
  }
}

// A signal output without a finite value under its component's parameters (the rate of a
// road that steps) may feed only inputs that do not read it.
void Loader::check_unavailable_driver(const Model& model, const Net& net) {
  const auto spec = [&](const PortRef& ref) -> const PortSpec& {
    return model.components[ref.component].component->declaration().ports[ref.port];
  };
  const auto driver = std::find_if(net.ports.begin(), net.ports.end(), [&](const PortRef& ref) {
    return spec(ref).direction == PortDirection::kOutput;
  });
  if (driver == net.ports.end() || spec(*driver).unavailable.empty()) return;
  for (const PortRef& ref : net.ports) {
    if (spec(ref).direction != PortDirection::kInput || spec(ref).unread) continue;
    const ComponentInstance& source = model.components[driver->component];
    throw ModelError(net.location,
                     fmt::format("'{}' feeds '{}', but component '{}' ({}) has no value for "
                                 "output '{}': {}",
                                 model.port_name(*driver), model.port_name(ref), source.name,
                                 source.type->name, spec(*driver).name, spec(*driver).unavailable));
  }
}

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
    model.outputs.push_back(resolve_output(name, target));
  }
}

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
      hold.value =
          value_in_unit(value_source(it->second), fmt::format("trim hold '{}'", text), "1");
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

// "component.item" in this file, "instance.output" of a subsystem (its named output), or a
// path into it ("front_left.damper.p_rebound").
Output Loader::resolve_output(const std::string& name, const YAML::Node& target,
                              const std::string& role_text) const {
  const std::string role = role_text.empty() ? fmt::format("output '{}'", name) : role_text;
  if (!target.IsScalar()) fail(target, fmt::format("{} must name 'component.observable'", role));
  const std::string text = target.Scalar();
  const Scope* scope = &scope_;
  std::string rest = text;
  while (true) {
    const std::size_t dot = rest.find('.');
    if (dot == std::string::npos) {
      fail(target, fmt::format("{}: '{}' is not of the form 'component.name'", role, text));
    }
    const std::string head = rest.substr(0, dot);
    const std::string tail = rest.substr(dot + 1);
    if (auto local = scope->components.find(head); local != scope->components.end()) {
      return component_output(name, local->second, tail, target, role);
    }
    auto sub = scope->subsystems.find(head);
    if (sub == scope->subsystems.end()) {
      fail(target, fmt::format("{}: unknown component '{}' in '{}'", role, head, text));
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
                : "";
        fail(target, fmt::format("{}: subsystem '{}' ({}) has no output '{}'{} (outputs: {})", role,
                                 head, inner.file, tail, component_note, join(available)));
      }
      Output output = found->second;
      output.name = name;
      output.location = where(target);
      return output;
    }
    scope = &inner;
    rest = tail;
  }
}

Output Loader::component_output(const std::string& name, int index, const std::string& item,
                                const YAML::Node& target, const std::string& role_text) const {
  const std::string role = role_text.empty() ? fmt::format("output '{}'", name) : role_text;
  const Model& model = context_.model;
  const Declaration& declaration = model.components[index].component->declaration();
  Output output{name, "", index, OutputSource::kObservable, -1, where(target)};
  if (int o = declaration.find_observable(item); o >= 0) {
    output.index = o;
    output.unit = declaration.observables[o].unit;
  } else if (int p = declaration.find_port(item); p >= 0) {
    output.source = OutputSource::kAcross;
    output.index = p;
    const PortSpec& spec = declaration.ports[p];
    output.unit =
        spec.domain == Domain::kSignal ? "1" : std::string(domain_info(spec.domain).across_unit);
  } else if (int v = declaration.find_variable(item); v >= 0) {
    output.source = OutputSource::kVariable;
    output.index = v;
    output.unit = declaration.variables[v].unit;
  } else {
    std::vector<std::string> available;
    for (const auto& spec : declaration.observables) available.push_back(spec.name);
    for (const auto& spec : declaration.ports) available.push_back(spec.name);
    for (const auto& spec : declaration.variables) available.push_back(spec.name);
    fail(target, fmt::format("{}: component '{}' ({}) has no observable, port or "
                             "variable '{}' (available: {})",
                             role, model.components[index].name, model.components[index].type->name,
                             item, join(available)));
  }
  return output;
}

double Loader::real_setting(const YAML::Node& node, const std::string& key,
                            const std::string& unit) {
  const YAML::Node value = node[key];
  if (!value.IsScalar()) fail(value, fmt::format("simulation '{}' must be a value", key));
  return value_in_unit(value_source(value), fmt::format("simulation '{}'", key), unit);
}

double Loader::value_in_unit(const ValueSource& source, const std::string& context,
                             const std::string& unit) {
  const Quantity q = evaluate(source, context);
  const Quantity expected = parse_unit(unit);
  if (q.dimension != expected.dimension &&
      !(q.dimension.dimensionless() && is_plain_number(source.text))) {
    throw ModelError(
        source.where,
        fmt::format("{}: '{}' has dimension {} but {} ({}) was "
                    "expected{}",
                    context, shown(source.text), q.dimension.to_string(), unit.empty() ? "1" : unit,
                    expected.dimension.to_string(), parameters_.override_note(source.text)));
  }
  return q.value;
}

void Loader::load_simulation(const YAML::Node& node, Model& model) {
  SimulationSettings& settings = model.settings;
  if (node) {
    if (!node.IsMap()) fail(node, "'simulation:' must be a map, e.g. {t_end: 2 s}");
    check_map_keys(node, "simulation");
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (key == "t_start") {
        settings.t_start = real_setting(node, key, "s");
      } else if (key == "t_end") {
        settings.t_end = real_setting(node, key, "s");
      } else if (key == "output_interval") {
        settings.output_interval = real_setting(node, key, "s");
        if (!(settings.output_interval > 0)) fail(it->second, "output_interval must be > 0");
      } else if (key == "rtol" || key == "atol") {
        const double tolerance = real_setting(node, key, "1");
        if (!(tolerance > 0 && tolerance < 1))
          fail(it->second, fmt::format("{} must be in (0, 1)", key));
        (key == "rtol" ? settings.rtol : settings.atol) = tolerance;
      } else if (key == "max_wall") {
        settings.max_wall = real_setting(node, key, "s");
        if (!(settings.max_wall > 0)) fail(it->second, "max_wall must be > 0");
      } else if (key == "max_step") {
        settings.max_step = real_setting(node, key, "s");
        if (!(settings.max_step > 0)) fail(it->second, "max_step must be > 0");
      } else if (key == "initial_step") {
        settings.initial_step = real_setting(node, key, "s");
        if (!(settings.initial_step > 0)) fail(it->second, "initial_step must be > 0");
      } else if (key == "max_steps") {
        settings.max_steps = integer_setting(node, key, 1);
      } else if (key == "max_rows") {
        settings.max_rows = static_cast<double>(integer_setting(node, key, 1));
      } else if (key == "on_violation") {
        const std::string policy = it->second.IsScalar() ? it->second.Scalar() : "";
        if (policy != "warn" && policy != "error") {
          fail(it->second,
               fmt::format("on_violation must be 'warn' (report each variable that leaves its "
                           "physical range, and go on) or 'error' (stop the run there){}",
                           policy.empty() ? "" : fmt::format(", not '{}'", shown(policy))));
        }
        settings.on_violation =
            policy == "error" ? ViolationPolicy::kError : ViolationPolicy::kWarn;
      } else if (key == "start") {
        const std::string start = it->second.Scalar();
        if (start != "given" && start != "equilibrium" && start != "settle") {
          fail(it->second,
               "start must be 'given' (start values as declared), 'equilibrium' "
               "(solve the deflections for static equilibrium first) or 'settle' "
               "(a damped run at frozen time first)");
        }
        settings.start_at_equilibrium = start == "equilibrium";
        settings.start_settled = start == "settle";
      } else if (key == "settle_time") {
        settings.settle_time = real_setting(node, key, "s");
        if (!(settings.settle_time > 0)) fail(it->second, "settle_time must be > 0");
      } else if (key == "settle_damping") {
        settings.settle_damping = real_setting(node, key, "N*s/m");
        if (!(settings.settle_damping > 0)) fail(it->second, "settle_damping must be > 0");
      } else if (key == "linear_solver") {
        settings.linear_solver = it->second.Scalar();
        if (settings.linear_solver != "auto" && settings.linear_solver != "klu" &&
            settings.linear_solver != "dense") {
          fail(it->second, "linear_solver must be auto, klu or dense");
        }
      } else if (key == "klu_ordering") {
        static const std::vector<std::string> kOrderings = {"amd", "colamd", "natural"};
        const auto found = std::find(kOrderings.begin(), kOrderings.end(), it->second.Scalar());
        if (found == kOrderings.end())
          fail(it->second, "klu_ordering must be amd, colamd or natural");
        settings.klu_ordering = static_cast<int>(found - kOrderings.begin());
      } else {
        fail(it->first,
             fmt::format("unknown simulation setting '{}' (known: t_start, t_end, "
                         "output_interval, rtol, atol, max_step, initial_step, max_wall, "
                         "max_steps, max_rows, on_violation, linear_solver, klu_ordering, start, "
                         "settle_time, settle_damping)",
                         key));
      }
    }
  }
  if (options_.t_end) settings.t_end = *options_.t_end;
  if (options_.max_wall) settings.max_wall = *options_.max_wall;
  if (options_.strict) settings.on_violation = ViolationPolicy::kError;
  if (!(settings.t_end > settings.t_start)) {
    // Point at the value that was given last: --t-end, else t_end, else t_start.
    SourceLocation location{file_, 0, 0};
    if (options_.t_end) {
      location = t_end_option();
    } else if (node && node["t_end"]) {
      location = where(node["t_end"]);
    } else if (node && node["t_start"]) {
      location = where(node["t_start"]);
    }
    throw ModelError(location,
                     fmt::format("simulation t_end ({:g} s) must be after t_start ({:g} s)",
                                 settings.t_end, settings.t_start));
  }
  if (settings.output_interval == 0.0)
    settings.output_interval = (settings.t_end - settings.t_start) / 500.0;
  check_row_count(node, settings);
}

long long Loader::integer_setting(const YAML::Node& node, const std::string& key,
                                  long long lowest) {
  const double value = real_setting(node, key, "1");
  std::string problem = integer_problem(value);
  if (problem.empty() && value < static_cast<double>(lowest)) {
    problem = fmt::format("{:g} is less than {}", value, lowest);
  }
  if (!problem.empty()) {
    throw ModelError(
        value_source(node[key]).where,
        fmt::format("simulation '{}' must be a whole number from {} to {:.0f}: {}{}", key, lowest,
                    kLargestExactInteger, problem, parameters_.override_note(node[key].Scalar())));
  }
  return static_cast<long long>(value);
}

void Loader::check_row_count(const YAML::Node& node, const SimulationSettings& settings) {
  const double rows = (settings.t_end - settings.t_start) / settings.output_interval + 1.0;
  if (rows <= settings.max_rows) return;
  // Blamed: --t-end, which overrides the netlist, else the output_interval that sets the
  // spacing. Without an output_interval there are 501 rows, too many only for a max_rows
  // below that.
  SourceLocation location{file_, 0, 0};
  std::string given;
  if (options_.t_end) {
    location = t_end_option();
  } else if (node && node["output_interval"]) {
    location = value_source(node["output_interval"]).where;
    given = node["output_interval"].Scalar();
  } else if (node && node["max_rows"]) {
    location = value_source(node["max_rows"]).where;
    given = node["max_rows"].Scalar();
  }
  const std::string count =
      std::isfinite(rows) ? fmt::format("{:.4g}", rows) : std::string("more than 1e308");
  throw ModelError(
      location, fmt::format("the run would write {} output rows ((t_end {:g} s - t_start {:g} s) "
                            "/ output_interval {:g} s + 1), more than max_rows ({:.0f}): "
                            "raise output_interval, shorten the run or raise "
                            "simulation.max_rows{}",
                            count, settings.t_end, settings.t_start, settings.output_interval,
                            settings.max_rows, parameters_.override_note(given)));
}

const ParsedFile& Loader::parsed_file(const std::string& path, const std::string& what,
                                      const SourceLocation& named_at,
                                      const std::string& context_text) {
  const std::string key = file_identity(path);
  if (auto found = context_.parsed_files.find(key); found != context_.parsed_files.end()) {
    return found->second;
  }
  const std::string text = read_yaml_text(path, what, named_at);
  ParsedFile parsed{parse_yaml(text, path, context_text), lines_of(text)};
  return context_.parsed_files.emplace(key, std::move(parsed)).first->second;
}

}  // namespace

namespace {

// The netlist file's text, parsed, and the files it reads, parsed once for every load
// that the search for a trim's effects makes.
struct ParsedNetlist {
  std::string path;
  YAML::Node root;
  std::shared_ptr<const std::vector<std::string>> lines;
  std::map<std::string, ParsedFile> files;
};

Model load_parsed(ParsedNetlist& netlist, const LoadOptions& options,
                  std::map<std::string, ParameterLookup>* lookups) {
  Model model;
  LoadContext context{options,
                      model,
                      {},
                      {},
                      {netlist.path},
                      {file_identity(netlist.path)},
                      0,
                      std::move(netlist.files),
                      lookups};
  Loader loader(netlist.path, netlist.lines, context, "");
  try {
    loader.load(netlist.root);
  } catch (const YAML::Exception& error) {
    netlist.files = std::move(context.parsed_files);
    throw ModelError(SourceLocation{netlist.path, error.mark.line + 1, error.mark.column + 1},
                     "unexpected YAML structure: " + error.msg);
  } catch (...) {
    netlist.files = std::move(context.parsed_files);
    throw;
  }
  netlist.files = std::move(context.parsed_files);
  return model;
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

// Finds the component parameters each trim unknown acts on, by loading the model again
// with the unknown moved, and checks that the unknowns act on them linearly.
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

Model load_with_lookups(const std::string& text, const std::string& path,
                        const LoadOptions& options,
                        std::map<std::string, ParameterLookup>* lookups) {
  ParsedNetlist netlist{path, parse_yaml(text, path), lines_of(text), {}};
  Model model = load_parsed(netlist, options, lookups);
  if (!model.trim.empty()) find_trim_effects(netlist, options, model);
  return model;
}

std::string netlist_text(const std::string& path) {
  return read_yaml_text(path, "netlist", SourceLocation{path, 0, 0});
}

}  // namespace

Model load_model_from_string(const std::string& text, const std::string& path,
                             const LoadOptions& options) {
  return load_with_lookups(text, path, options, nullptr);
}

Model load_model(const std::string& path, const LoadOptions& options) {
  return load_model_from_string(netlist_text(path), path, options);
}

Model load_model_with_lookups(const std::string& path, const LoadOptions& options,
                              const std::vector<std::string>& names,
                              std::vector<ParameterLookup>& lookups) {
  std::map<std::string, ParameterLookup> by_name;
  for (const std::string& name : names) by_name.emplace(name, ParameterLookup{});
  Model model = load_with_lookups(netlist_text(path), path, options, &by_name);
  lookups.clear();
  for (const std::string& name : names) lookups.push_back(by_name.at(name));
  return model;
}

}  // namespace hpsim
