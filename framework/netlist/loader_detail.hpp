// What the parts of the netlist loader share: the loader of one netlist file, its
// parameters and the state of the whole load. Internal to framework/netlist/; the interface
// is netlist.hpp.
#pragma once

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "framework/core/component.hpp"
#include "framework/core/interruption.hpp"
#include "framework/core/model.hpp"
#include "framework/core/registry.hpp"
#include "framework/core/units.hpp"
#include "framework/netlist/netlist.hpp"

// Hidden from the shared library's exports: only the loader's own files use these.
#pragma GCC visibility push(hidden)

namespace hpsim::netlist_detail {

// --- Text and locations (yaml_source.cpp, message_text.cpp, parameters.cpp) ---

SourceLocation location_of(const std::string& file, const YAML::Node& node);
// The location of the character `offset` into a scalar that starts at `where`.
SourceLocation at_offset(SourceLocation where, std::size_t offset);
// A file as the file system resolves it (links, ".."), or `path` as given when that fails.
std::string file_identity(const std::string& path);
std::shared_ptr<const std::vector<std::string>> lines_of(const std::string& text);
// The comment ("# ...") that ends the line of the value at `where`, without its '#'.
std::string comment_at(const std::vector<std::string>& lines, const SourceLocation& where);

bool is_identifier(const std::string& name);
std::string join(const std::vector<std::string>& items);
bool is_plain_number(const std::string& text);
// A value's text as messages show it: a generated or mistaken value can be megabytes.
std::string shown(const std::string& text);
// "a -> b -> c -> d -> [N more] -> w -> x -> y -> z": a long chain shows its ends only.
std::string chain_text(const std::vector<std::string>& links,
                       const std::string& separator = " -> ");

// Every integer up to 2^53 has an exact double; past that a "whole" value is an accident
// of rounding, and beyond 2^63 its conversion to an integer is undefined.
constexpr double kLargestExactInteger = 9007199254740992.0;

// Why `value` is not an integer, or "" when it is one.
std::string integer_problem(double value);

// SIGINT and SIGTERM stop a load between two items; polled for each parameter, component,
// subsystem, net and output, so that a huge netlist stops within a fraction of a second.
inline void stop_if_interrupted(const std::string& file) {
  if (interruption_signal() != 0) throw_if_interrupted("while loading " + file);
}

// True for a bare word other than a constant (`pi`, `g_n`): the value of a choice or text
// parameter, passed through model parameters as `$name`. A unit symbol alone ("A", "m")
// is a word as well; a quantity has a number.
bool is_word(const std::string& text);

// --- The state of a load ---

class Loader;
// Reads a component's parameters from its netlist entry (components.cpp).
class NetlistParameterReader;
// A `simulation:` setting as the table of settings reads it (simulation_settings.cpp).
class SimulationSettingValue;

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

// The names a netlist file resolves, and what a subsystem file shows the file that
// instantiates it: its ports and its named outputs.
struct Scope {
  std::map<std::string, int> components;                     // local name -> model index
  std::map<std::string, std::unique_ptr<Scope>> subsystems;  // instance name -> its scope
  std::map<std::string, std::vector<PortRef>> ports;         // a subsystem's external ports
  std::map<std::string, Output> outputs;                     // a subsystem's named outputs
  std::string file;
};

// A YAML file as the loader keeps it: its document, and its lines, to see whether a scalar
// was quoted.
struct ParsedFile {
  YAML::Node root;
  std::shared_ptr<const std::vector<std::string>> lines;
};

// Shared by the loaders of a model and of all its subsystem files.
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

// The parameters of one netlist file, evaluated when first asked for (parameters.cpp).
class ModelParameters {
 public:
  struct Entry {
    ValueSource source;
    std::optional<Quantity> value;
    bool evaluating = false;
    std::string comment;  // of its declaration, kept when --set or an instance changes it
  };

  explicit ModelParameters(Loader& loader) : loader_(loader) {}
  void add(const std::string& name, ValueSource source, std::string comment = "") {
    if (entries_.count(name) == 0) declared_.push_back(name);
    entries_[name] = Entry{std::move(source), std::nullopt, false, std::move(comment)};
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

// Loads one netlist file, the top-level one or a subsystem's, into the context's model.
// Its members are defined in the files named above each group.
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

  // The top-level netlist: fills the context's model (netlist.cpp).
  void load(const YAML::Node& root);
  // A subsystem file, with the parameter values its instance gives (evaluated in the
  // instantiating file) located at `instance` (subsystems.cpp).
  void load_subsystem(const YAML::Node& root, const std::vector<InstanceValue>& instance_values,
                      const SourceLocation& instance);
  Scope take_scope() { return std::move(scope_); }

  // parameters.cpp
  Quantity evaluate(const ValueSource& source, const std::string& context);
  // The value of `source` in SI, checked to have the dimension of `unit`; a plain number
  // ("5") is read in `unit` (SI for every component parameter, whose units are SI).
  double value_in_unit(const ValueSource& source, const std::string& context,
                       const std::string& unit);

  // yaml_source.cpp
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
  friend class SimulationSettingValue;

  // yaml_source.cpp
  void check_map_keys(const YAML::Node& map, const std::string& what);
  // A netlist's root: a map of the known top-level keys.
  void check_top_level_keys(const YAML::Node& root);

  // parameters.cpp
  void include_parameters(const YAML::Node& node);
  void load_parameters(const YAML::Node& node);
  void apply_parameter_overrides();
  // Fills the lookups (load_model_with_lookups) that name a parameter of this file: "ms" at
  // the top level, "damper.piston_diameter" in the subsystem instance `damper`.
  void record_parameter_lookups();
  // Adds this file's parameters, evaluated, to the model's list (Model::parameters).
  void record_model_parameters();
  void check_overrides_consumed(const Model& model);

  // fluid.cpp
  void load_fluid(const YAML::Node& node, Model& model);

  // components.cpp
  void load_plugins(const YAML::Node& node);
  void load_components(const YAML::Node& node, Model& model);
  // A component entry with a `type:`, named at `name_node`: its type looked up, its
  // parameters read and checked, and the instance built from them added to the model.
  void load_component(const std::string& name, const YAML::Node& name_node, const YAML::Node& entry,
                      Model& model);
  // "" or a note naming the keys of a component's entry that its type does not declare.
  std::string unknown_parameters_note(const YAML::Node& entry, const ComponentType& type);

  // subsystems.cpp
  void instantiate_subsystem(const std::string& name, const YAML::Node& key,
                             const YAML::Node& entry);
  // "\n  in subsystem 'a.b' (file) instantiated at ...", the line an error from inside the
  // subsystem at nesting `level` gets; "" when a deep nesting leaves it out.
  std::string enclosing_subsystem_line(std::size_t level, const std::string& qualified,
                                       const std::string& child_file, const YAML::Node& key);
  void load_ports(const YAML::Node& node);

  // connections.cpp
  // The ports a reference names: one component port, or all the ports behind a
  // subsystem's external port (`direct` is then false).
  std::vector<PortRef> resolve_ports(const YAML::Node& node, const Model& model, bool& direct);
  void load_connections(const YAML::Node& node, Model& model);
  void merge_nets_across_files(Model& model);
  void check_signal_inputs(const Model& model);
  void check_unavailable_driver(const Model& model, const Net& net);
  void check_signal_units(const Model& model, const Net& net);

  // outputs.cpp
  // `role` names the reference in errors: "output 'az'".
  Output component_output(const std::string& name, int component, const std::string& item,
                          const SourceLocation& at, const std::string& role) const;
  // An entry of `outputs:`: 'component.item', {of: component.item, unit: U} to record it in
  // the unit U (of its dimension), or {value: EXPRESSION, unit: U} for an expression over
  // items (SI, or U of its dimension).
  Output resolve_output_entry(const std::string& name, const YAML::Node& entry);
  Output expression_output(const std::string& name, const YAML::Node& value);
  // `role` empty: "output 'NAME'".
  Output resolve_output(const std::string& name, const YAML::Node& target,
                        const std::string& role = "") const;
  // The item `text` names, for errors located at `at`.
  Output resolve_reference(const std::string& name, const std::string& text,
                           const SourceLocation& at, const std::string& role) const;
  // Resolves what each sampled component of this file observes (Builder::observed_input).
  void resolve_observed_inputs(Model& model);
  void load_outputs(const YAML::Node& node, Model& model);

  // trim.cpp
  // A `trim:` section: its unknowns (parameters of this file or of its components) and its
  // targets, added to model.trim.
  void load_trim(const YAML::Node& node, Model& model);
  TrimUnknown trim_unknown(const YAML::Node& entry, const Model& model);

  // simulation_settings.cpp
  void load_simulation(const YAML::Node& node, Model& model);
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

// --- The load of a whole model (netlist.cpp, trim.cpp) ---

// The netlist file's text, parsed, and the files it reads, parsed once for every load
// that the search for a trim's effects makes.
struct ParsedNetlist {
  std::string path;
  YAML::Node root;
  std::shared_ptr<const std::vector<std::string>> lines;
  std::map<std::string, ParsedFile> files;
};

// The model of `netlist` under `options`; `lookups` (if any) filled in as the load meets
// the names it holds.
Model load_parsed(ParsedNetlist& netlist, const LoadOptions& options,
                  std::map<std::string, ParameterLookup>* lookups);

// Finds the component parameters each trim unknown acts on, by loading the model again
// with the unknown moved, and checks that the unknowns act on them linearly.
void find_trim_effects(ParsedNetlist& netlist, const LoadOptions& options, Model& model);

}  // namespace hpsim::netlist_detail

#pragma GCC visibility pop
