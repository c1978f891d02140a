// Optimization studies (`kind: optimize`): the study file's variables, objective,
// constraints, robust repeats and NLopt algorithm, checked on the model before anything
// runs. The running is in study/optimize.cpp. See docs/studies.md.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "framework/core/expression.hpp"
#include "framework/core/suggest.hpp"
#include "framework/core/units.hpp"
#include "framework/netlist/netlist.hpp"
#include "study/case_metrics.hpp"
#include "study/study_detail.hpp"

namespace hpsim {

std::string DesignVariable::text(double si) const {
  const double value = std::clamp(si, min, max) / unit_scale;
  const std::string number = fmt::format("{:.10g}", value);
  return unit.empty() ? number : number + " " + unit;
}

namespace study_detail {

const std::vector<NloptAlgorithm>& nlopt_algorithms() {
  static const std::vector<NloptAlgorithm> algorithms = {
      {"cobyla", "LN_COBYLA", false, true, false,
       "local, linear approximations; inequality constraints"},
      {"bobyqa", "LN_BOBYQA", false, false, false,
       "local, quadratic model; bounds only, 2 or more variables"},
      {"newuoa", "LN_NEWUOA_BOUND", false, false, false,
       "local, quadratic model; bounds only, 2 or more variables"},
      {"sbplx", "LN_SBPLX", false, false, false, "local, Nelder-Mead on subspaces; bounds only"},
      {"neldermead", "LN_NELDERMEAD", false, false, false, "local simplex; bounds only"},
      {"praxis", "LN_PRAXIS", false, false, true, "local, principal axes; bounds only"},
      {"auglag", "AUGLAG", false, true, false,
       "augmented Lagrangian around a bounds-only local algorithm ('local:', default bobyqa); "
       "inequality constraints"},
      {"direct", "GN_DIRECT", true, false, false, "global, dividing rectangles; bounds only"},
      {"direct_l", "GN_DIRECT_L", true, false, false, "global, locally biased DIRECT; bounds only"},
      {"orig_direct", "GN_ORIG_DIRECT", true, true, false, "global DIRECT; inequality constraints"},
      {"orig_direct_l", "GN_ORIG_DIRECT_L", true, true, false,
       "global, locally biased DIRECT; inequality constraints"},
      {"crs2_lm", "GN_CRS2_LM", true, false, true, "global, controlled random search; bounds only"},
      {"isres", "GN_ISRES", true, true, true, "global evolution strategy; inequality constraints"},
      {"esch", "GN_ESCH", true, false, true, "global evolutionary; bounds only"},
      {"ags", "GN_AGS", true, true, false,
       "global, space-filling curves; inequality constraints, up to 10 variables"},
  };
  return algorithms;
}

const NloptAlgorithm* find_nlopt_algorithm(const std::string& name) {
  for (const NloptAlgorithm& algorithm : nlopt_algorithms()) {
    if (algorithm.name == name) return &algorithm;
  }
  return nullptr;
}

namespace {

const std::set<std::string> kVariableKeys = {"min",     "max",    "start", "scale",
                                             "integer", "choice", "set"};
const std::set<std::string> kAlgorithmKeys = {"name",     "max_evaluations",     "xtol_rel",
                                              "ftol_rel", "initial_step",        "local",
                                              "seed",     "constraint_tolerance"};
// Past this many local optimizations (enumerated combinations x multistart) a study is a
// mistake, refused before anything runs.
constexpr std::size_t kMaxRuns = 1000;

void check_keys(const std::string& path, const YAML::Node& map, const std::set<std::string>& keys,
                const std::string& what) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (keys.count(key) != 0) continue;
    fail(path, it->first,
         fmt::format("{}: unknown key '{}'{} (expected one of: {})", what, key,
                     did_you_mean(key, {keys.begin(), keys.end()}), fmt::join(keys, ", ")));
  }
}

// A whole number in [lowest, highest] at `node`.
int whole_number(const std::string& path, const YAML::Node& node, const std::string& what,
                 int lowest, int highest) {
  const std::string text = scalar(path, node, what);
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < lowest || value > highest) {
    fail(path, node,
         fmt::format("{} must be a whole number from {} to {} (got '{}')", what, lowest, highest,
                     text));
  }
  return static_cast<int>(value);
}

// A positive number at `node` (a tolerance, a step).
double positive_number(const std::string& path, const YAML::Node& node, const std::string& what) {
  const std::string text = scalar(path, node, what);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(value > 0.0) || !std::isfinite(value)) {
    fail(path, node, fmt::format("{} must be a number > 0 (got '{}')", what, text));
  }
  return value;
}

// A value given for `name` (a bound or a start), of the dimension of the model's value.
double quantity_for(const std::string& path, const YAML::Node& node, const std::string& what,
                    const std::string& name, const Quantity& model_value) {
  const std::string text = scalar(path, node, what);
  EvaluatedExpression given;
  try {
    given = evaluate_expression_detailed(text, {});
  } catch (const ExpressionError& error) {
    fail(path, node,
         fmt::format("{} '{}' of '{}' is not a value: {}", what, text, name, error.what()));
  }
  const Dimension& expected = model_value.dimension;
  if (given.plain_number && !expected.dimensionless()) {
    fail(path, node,
         fmt::format("{} '{}' of '{}' has no unit, and the parameter is in {}: write the unit",
                     what, text, name, expected.name()));
  }
  if (given.quantity.dimension != expected) {
    fail(path, node,
         fmt::format("{} '{}' of '{}' has dimension {}, but the parameter is in {}", what, text,
                     name, given.quantity.dimension.name(), expected.name()));
  }
  if (!std::isfinite(given.quantity.value)) {
    fail(path, node, fmt::format("{} '{}' of '{}' is not finite", what, text, name));
  }
  return given.quantity.value;
}

// The unit a variable is shown in: that of its `min:` when it is "<number> <unit>",
// else the SI unit of its dimension.
void choose_unit(const std::string& text, const Dimension& dimension, DesignVariable& variable) {
  char* end = nullptr;
  (void)std::strtod(text.c_str(), &end);
  std::string unit = end == text.c_str() ? "" : std::string(end);
  unit.erase(0, unit.find_first_not_of(' '));
  unit.erase(unit.find_last_not_of(' ') + 1);
  if (!unit.empty()) {
    try {
      const Quantity scale = parse_unit(unit);
      if (scale.dimension == dimension && scale.value > 0.0) {
        variable.unit = unit;
        variable.unit_scale = scale.value;
        return;
      }
    } catch (const UnitError&) {
      // An expression ("2 * 3 mm"): the SI unit below.
    }
  }
  variable.unit = dimension.dimensionless() ? "" : dimension.name();
  try {
    variable.unit_scale = variable.unit.empty() ? 1.0 : parse_unit(variable.unit).value;
  } catch (const UnitError&) {
    variable.unit = dimension.to_string();
    variable.unit_scale = 1.0;
  }
}

// A variable as the study file gives it, before the model's values are known.
struct VariableEntry {
  YAML::Node key, value;
  DesignVariable variable;
  std::vector<YAML::Node> parameter_nodes;  // where each of variable.parameters is named
};

// `set: [names...]`: the `--set` names a variable sets together (the eight corners of a
// truck), or the variable's own name.
void read_parameters(const std::string& path, VariableEntry& entry) {
  DesignVariable& variable = entry.variable;
  const YAML::Node set = entry.value.IsMap() ? entry.value["set"] : YAML::Node();
  if (!set) {
    variable.parameters = {variable.name};
    entry.parameter_nodes = {entry.key};
    return;
  }
  std::vector<YAML::Node> names;
  if (set.IsSequence()) {
    for (const YAML::Node& name : set) names.push_back(name);
  } else {
    names.push_back(set);
  }
  if (names.empty()) fail(path, set, fmt::format("variable '{}': 'set:' is empty", variable.name));
  for (const YAML::Node& node : names) {
    const std::string name = scalar(path, node, "a 'set:' name");
    for (std::size_t earlier = 0; earlier < variable.parameters.size(); ++earlier) {
      if (variable.parameters[earlier] == name) {
        fail(path, node,
             fmt::format("variable '{}': 'set:' names '{}' twice (first at {})", variable.name,
                         name, located(path, entry.parameter_nodes[earlier]).to_string()));
      }
    }
    variable.parameters.push_back(name);
    entry.parameter_nodes.push_back(node);
  }
}

VariableEntry read_variable(const std::string& path, const YAML::Node& key,
                            const YAML::Node& value) {
  VariableEntry entry;
  entry.key.reset(key);
  entry.value.reset(value);
  entry.variable.name = scalar(path, key, "a variable's name");
  check_column_name(path, key, "a variable name", entry.variable.name);
  const std::string& name = entry.variable.name;
  if (!value.IsMap()) {
    fail(path, value,
         fmt::format("variable '{}': give {{min: ..., max: ...}} (with 'scale: log', 'start: "
                     "...'), {{min: 1, max: 4, integer: true}} or {{choice: [a, b]}}",
                     name));
  }
  check_keys(path, value, kVariableKeys, fmt::format("variable '{}'", name));
  if (const YAML::Node choice = value["choice"]) {
    for (const char* other : {"min", "max", "start", "scale", "integer"}) {
      if (value[other]) {
        fail(path, value[other],
             fmt::format("variable '{}': 'choice:' lists its values; '{}:' does not go with it",
                         name, other));
      }
    }
    if (!choice.IsSequence() || choice.size() == 0) {
      fail(path, choice, fmt::format("variable '{}': 'choice:' must be a non-empty list", name));
    }
    for (const YAML::Node& option : choice) {
      const std::string text = scalar(path, option, "a choice");
      if (std::find(entry.variable.values.begin(), entry.variable.values.end(), text) !=
          entry.variable.values.end()) {
        fail(path, option, fmt::format("variable '{}': 'choice:' lists '{}' twice", name, text));
      }
      entry.variable.values.push_back(text);
    }
    return entry;
  }
  for (const char* bound : {"min", "max"}) {
    if (!value[bound]) {
      fail(path, value, fmt::format("variable '{}': '{}:' is missing", name, bound));
    }
  }
  if (const YAML::Node integer = value["integer"]) {
    const std::string text = scalar(path, integer, "'integer'");
    if (text != "true" && text != "false") fail(path, integer, "'integer' is true or false");
    if (text == "true") {
      for (const char* other : {"start", "scale"}) {
        if (value[other]) {
          fail(path, value[other],
               fmt::format("variable '{}': an integer variable is enumerated from min to max; "
                           "'{}:' does not go with it",
                           name, other));
        }
      }
      const int low =
          whole_number(path, value["min"], "'min' of an integer variable", -1000000, 1000000);
      const int high =
          whole_number(path, value["max"], "'max' of an integer variable", -1000000, 1000000);
      if (high < low) {
        fail(path, value["max"],
             fmt::format("variable '{}': max {} is below min {}", name, high, low));
      }
      if (high - low >= static_cast<int>(kMaxRuns)) {
        fail(path, value["max"],
             fmt::format("variable '{}': {} values from {} to {} is more than {} local "
                         "optimizations",
                         name, high - low + 1, low, high, kMaxRuns));
      }
      for (int v = low; v <= high; ++v) entry.variable.values.push_back(std::to_string(v));
    }
  }
  if (const YAML::Node scale = value["scale"]) {
    const std::string text = scalar(path, scale, "'scale'");
    if (text != "linear" && text != "log") {
      fail(path, scale,
           fmt::format("variable '{}': 'scale' is linear or log (got '{}')", name, text));
    }
    entry.variable.log_scale = text == "log";
  }
  return entry;
}

// The bounds and start of a continuous variable, checked against the model's value.
void read_bounds(const std::string& path, VariableEntry& entry, const ParameterLookup& lookup) {
  DesignVariable& variable = entry.variable;
  const std::string& name = variable.name;
  if (!lookup.value) {
    fail(path, entry.key,
         fmt::format("variable '{}': the model gives it '{}', not a number: a word or a list is "
                     "enumerated with {{choice: [...]}}",
                     name, lookup.text));
  }
  const YAML::Node min = entry.value["min"], max = entry.value["max"];
  variable.min = quantity_for(path, min, "min", name, *lookup.value);
  variable.max = quantity_for(path, max, "max", name, *lookup.value);
  choose_unit(min.Scalar(), lookup.value->dimension, variable);
  if (!(variable.min < variable.max)) {
    fail(path, max,
         fmt::format("variable '{}': max {} must be above min {}", name, max.Scalar(),
                     min.Scalar()));
  }
  if (variable.log_scale && !(variable.min > 0.0)) {
    fail(path, min,
         fmt::format("variable '{}': a log scale needs min > 0 (got {})", name, min.Scalar()));
  }
  if (const YAML::Node start = entry.value["start"]) {
    variable.start = quantity_for(path, start, "start", name, *lookup.value);
    if (variable.start < variable.min || variable.start > variable.max) {
      fail(path, start,
           fmt::format("variable '{}': start {} is outside [{}, {}]", name, start.Scalar(),
                       min.Scalar(), max.Scalar()));
    }
  } else {
    variable.start = lookup.value->value;
    if (variable.start < variable.min || variable.start > variable.max) {
      fail(path, entry.key,
           fmt::format("variable '{}': the model's value {} is outside [{}, {}]: give 'start:'",
                       name, lookup.text, min.Scalar(), max.Scalar()));
    }
  }
}

// The model at one point of the design space must load: a bound outside a parameter's
// own bounds (or one that breaks another parameter's) is found here, in the loader's
// words, before anything runs.
void probe(const std::string& path, const YAML::Node& at, const Study& study,
           const Overrides& overrides, const std::string& what) {
  LoadOptions options;
  options.overrides = overrides;
  options.t_end = study.t_end;
  try {
    (void)load_model(study.model_path(study.variants.front()), options);
  } catch (const ModelError& error) {
    fail(path, at, fmt::format("{}: the model does not load: {}", what, error.what()));
  }
}

// The design's overrides with every variable at its start (enumerated: the first value).
Overrides start_overrides(const Study& study) {
  Overrides overrides = study.variants.front().overrides;
  for (const DesignVariable& variable : study.optimization.variables) {
    for (const std::string& parameter : variable.parameters) {
      overrides.emplace_back(parameter, variable.continuous() ? variable.text(variable.start)
                                                              : variable.values.front());
    }
  }
  return overrides;
}

Overrides with_value(const Overrides& overrides, const DesignVariable& variable,
                     const std::string& value) {
  Overrides changed = overrides;
  for (auto& [key, text] : changed) {
    if (std::find(variable.parameters.begin(), variable.parameters.end(), key) !=
        variable.parameters.end())
      text = value;
  }
  return changed;
}

// The objective's or a constraint's metric: added to the study's metrics unless one of
// that name is there already (the same metric); returns its index.
std::size_t add_metric(const std::string& path, const YAML::Node& entry, Study& study,
                       std::vector<YAML::Node>& where) {
  MetricSpec metric = read_metric(path, entry);
  for (std::size_t m = 0; m < study.metrics.size(); ++m) {
    const MetricSpec& known = study.metrics[m];
    if (known.name != metric.name) continue;
    if (known.output != metric.output || known.statistic != metric.statistic ||
        known.period != metric.period || known.velocity != metric.velocity) {
      fail(path, entry,
           fmt::format("metric name '{}' is taken by another metric ({} of {}): give this one "
                       "another 'name:'",
                       metric.name, known.statistic, known.output));
    }
    return m;
  }
  study.metrics.push_back(metric);
  where.push_back(entry);
  return study.metrics.size() - 1;
}

void read_algorithm(const std::string& path, const YAML::Node& root, Study& study) {
  Optimization& optimization = study.optimization;
  const YAML::Node node = root["algorithm"];
  if (!node) {
    optimization.max_evaluations = 100;
  } else {
    if (!node.IsMap()) {
      fail(path, node, "'algorithm:' must be a map {name: cobyla, max_evaluations: 200, ...}");
    }
    check_keys(path, node, kAlgorithmKeys, "algorithm");
    if (node["name"]) optimization.algorithm = scalar(path, node["name"], "the algorithm's name");
    if (node["max_evaluations"]) {
      optimization.max_evaluations =
          whole_number(path, node["max_evaluations"], "'max_evaluations'", 1, 1000000);
    }
    if (node["xtol_rel"]) {
      optimization.xtol_rel = positive_number(path, node["xtol_rel"], "'xtol_rel'");
    }
    if (node["ftol_rel"]) {
      optimization.ftol_rel = positive_number(path, node["ftol_rel"], "'ftol_rel'");
    }
    if (node["initial_step"]) {
      optimization.initial_step = positive_number(path, node["initial_step"], "'initial_step'");
      if (optimization.initial_step > 1.0) {
        fail(path, node["initial_step"],
             "'initial_step' is a fraction of each variable's range: at most 1");
      }
    }
    if (node["constraint_tolerance"]) {
      optimization.constraint_tolerance =
          positive_number(path, node["constraint_tolerance"], "'constraint_tolerance'");
    }
    if (node["seed"]) {
      optimization.seed =
          static_cast<unsigned>(whole_number(path, node["seed"], "'seed'", 0, 1 << 30));
    }
  }
  std::string& name = optimization.algorithm;
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const YAML::Node at = node && node["name"] ? node["name"] : (node ? node : root);
  std::vector<std::string> names, constrained;
  for (const NloptAlgorithm& algorithm : nlopt_algorithms()) {
    names.push_back(algorithm.name);
    if (algorithm.constraints) constrained.push_back(algorithm.name);
  }
  // NLopt's own names are taken too: LN_COBYLA is cobyla.
  for (const NloptAlgorithm& algorithm : nlopt_algorithms()) {
    std::string nlopt_name = algorithm.nlopt_name;
    std::transform(nlopt_name.begin(), nlopt_name.end(), nlopt_name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (name == nlopt_name) name = algorithm.name;
  }
  const NloptAlgorithm* algorithm = find_nlopt_algorithm(name);
  if (algorithm == nullptr) {
    if (name.starts_with("ld_") || name.starts_with("gd_") || name == "slsqp" || name == "mma" ||
        name == "ccsaq" || name == "lbfgs" || name == "stogo") {
      fail(path, at,
           fmt::format("algorithm '{}' needs the objective's gradient, which a simulation does "
                       "not give; the derivative-free ones are: {}",
                       name, fmt::join(names, ", ")));
    }
    fail(path, at,
         fmt::format("unknown algorithm '{}'{} (known: {})", name, did_you_mean(name, names),
                     fmt::join(names, ", ")));
  }
  if (!optimization.constraints.empty() && !algorithm->constraints) {
    fail(path, at,
         fmt::format("algorithm '{}' takes bounds only, and the study has {} constraint{}: use "
                     "one that takes inequality constraints ({}), or auglag with '{}' as its "
                     "'local:'",
                     name, optimization.constraints.size(),
                     optimization.constraints.size() == 1 ? "" : "s", fmt::join(constrained, ", "),
                     name));
  }
  if (algorithm->global && !(node && node["max_evaluations"])) {
    fail(path, at,
         fmt::format("a global algorithm ({}) stops only at 'max_evaluations:': give it", name));
  }
  if (optimization.max_evaluations == 0) optimization.max_evaluations = 100;
  std::size_t continuous = 0;
  for (const DesignVariable& variable : optimization.variables)
    continuous += variable.continuous() ? 1 : 0;
  if ((name == "bobyqa" || name == "newuoa") && continuous < 2) {
    fail(path, at,
         fmt::format("{} needs 2 or more continuous variables, and the study has {}: use cobyla, "
                     "sbplx or neldermead",
                     name, continuous));
  }
  if (name == "ags" && continuous > 10) {
    fail(path, at, fmt::format("ags takes up to 10 variables, and the study has {}", continuous));
  }
  if (node && node["local"]) {
    if (name != "auglag") {
      fail(path, node["local"], "'local:' is the subsidiary algorithm of auglag only");
    }
    optimization.local_algorithm = scalar(path, node["local"], "'local'");
    const NloptAlgorithm* local = find_nlopt_algorithm(optimization.local_algorithm);
    if (local == nullptr || local->global || local->constraints) {
      std::vector<std::string> bounded;
      for (const NloptAlgorithm& candidate : nlopt_algorithms()) {
        if (!candidate.global && !candidate.constraints) bounded.push_back(candidate.name);
      }
      fail(path, node["local"],
           fmt::format("auglag's 'local:' must be a local, bounds-only algorithm ({}), not '{}'",
                       fmt::join(bounded, ", "), optimization.local_algorithm));
    }
  } else if (name == "auglag") {
    optimization.local_algorithm = continuous >= 2 ? "bobyqa" : "sbplx";
  }
}

}  // namespace

void read_optimization(const YAML::Node& root, const std::string& path, Study& study) {
  Optimization& optimization = study.optimization;
  const YAML::Node model = root["model"];
  if (!model) fail(path, root, "an optimization study needs 'model:', the model it tunes");
  VariantSpec baseline{Study::kBaselineCase, scalar(path, model, "'model'"),
                       read_overrides(path, root["set"])};
  check_model_exists(path, model, study, baseline);
  study.variants.push_back(baseline);

  const YAML::Node variables = root["variables"];
  if (!variables || !variables.IsMap() || variables.size() == 0) {
    fail(path, variables ? variables : root,
         "'variables:' must be a map of parameter: {min: ..., max: ...} (or {choice: [...]})");
  }
  std::vector<VariableEntry> entries;
  std::vector<std::string> names;
  for (auto it = variables.begin(); it != variables.end(); ++it) {
    entries.push_back(read_variable(path, it->first, it->second));
    read_parameters(path, entries.back());
    const std::vector<std::string>& parameters = entries.back().variable.parameters;
    names.insert(names.end(), parameters.begin(), parameters.end());
  }
  if (const YAML::Node robust = root["robust"]) {
    if (!robust.IsMap() || !robust["repeats"] || robust.size() != 1) {
      fail(path, robust,
           "'robust:' must be {repeats: {parameter: [values]}}, e.g. {repeats: "
           "{seed: [1, 2, 3]}}");
    }
    const auto repeats = read_lists(path, robust["repeats"], "repeats");
    if (repeats.size() != 1)
      fail(path, robust["repeats"], "'repeats:' takes one parameter (e.g. seed)");
    study.repeats = repeats.front();
    names.push_back(study.repeats.first);
  }

  std::vector<ParameterLookup> lookups;
  const Model loaded = load_baseline(path, model, study, baseline, names, lookups);
  std::size_t next = 0;
  for (VariableEntry& entry : entries) {
    const ParameterLookup& first = lookups[next];
    for (std::size_t p = 0; p < entry.variable.parameters.size(); ++p, ++next) {
      const std::string& name = entry.variable.parameters[p];
      if (!lookups[next].found) {
        fail(path, entry.parameter_nodes[p],
             fmt::format("unknown variable '{}': {}", name,
                         unknown_parameter_message(study, baseline, name)));
      }
      const bool same = lookups[next].value && first.value
                            ? lookups[next].value->value == first.value->value &&
                                  lookups[next].value->dimension == first.value->dimension
                            : lookups[next].text == first.text;
      if (!same && !(entry.value["start"] || !entry.variable.continuous())) {
        fail(path, entry.parameter_nodes[p],
             fmt::format("variable '{}': the model gives '{}' the value {}, and '{}' {}: give "
                         "'start:'",
                         entry.variable.name, entry.variable.parameters.front(), first.text, name,
                         lookups[next].text));
      }
      if (entry.variable.continuous() && lookups[next].value && first.value &&
          lookups[next].value->dimension != first.value->dimension) {
        fail(path, entry.parameter_nodes[p],
             fmt::format("variable '{}': '{}' is in {}, and '{}' in {}", entry.variable.name,
                         entry.variable.parameters.front(), first.value->dimension.name(), name,
                         lookups[next].value->dimension.name()));
      }
    }
    entry.variable.model_text = first.text;
    if (entry.variable.continuous()) read_bounds(path, entry, first);
    optimization.variables.push_back(entry.variable);
  }
  if (!study.repeats.first.empty() && !lookups.back().found) {
    fail(path, root["robust"]["repeats"],
         fmt::format("unknown parameter '{}': {}", study.repeats.first,
                     unknown_parameter_message(study, baseline, study.repeats.first)));
  }

  // The objective and the constraints are metrics of the study, after any of `metrics:`.
  std::vector<YAML::Node> where(study.metrics.size());
  const YAML::Node metrics = root["metrics"];
  for (std::size_t m = 0; m < where.size(); ++m) where[m].reset(metrics[m]);
  const YAML::Node objective = root["objective"];
  if (!objective || !objective.IsMap()) {
    fail(path, objective ? objective : root,
         "'objective:' must be a map {output: ..., statistic: ..., goal: minimize}");
  }
  check_keys(path, objective, {"output", "statistic", "name", "goal", "period", "velocity"},
             "the objective");
  optimization.objective = add_metric(path, objective, study, where);
  if (const YAML::Node goal = objective["goal"]) {
    const std::string text = scalar(path, goal, "'goal'");
    if (text != "minimize" && text != "maximize") {
      fail(path, goal, fmt::format("'goal' is minimize or maximize (got '{}')", text));
    }
    optimization.maximize = text == "maximize";
  }
  std::vector<YAML::Node> limit_nodes;
  if (const YAML::Node constraints = root["constraints"]) {
    if (!constraints.IsSequence()) {
      fail(path, constraints,
           "'constraints:' must be a list of {output: ..., statistic: ..., max: ...}");
    }
    for (const YAML::Node& entry : constraints) {
      if (!entry.IsMap()) {
        fail(path, entry, "a constraint must be a map {output: ..., statistic: ..., max: ...}");
      }
      check_keys(path, entry, {"output", "statistic", "name", "max", "min", "period", "velocity"},
                 "a constraint");
      if (!entry["max"] && !entry["min"]) {
        fail(path, entry, "a constraint needs 'max:' or 'min:' (or both), with its unit");
      }
      const std::size_t metric = add_metric(path, entry, study, where);
      for (const char* side : {"max", "min"}) {
        if (!entry[side]) continue;
        DesignConstraint constraint;
        constraint.metric = metric;
        constraint.upper = std::string(side) == "max";
        constraint.limit_text = scalar(path, entry[side], fmt::format("'{}'", side));
        optimization.constraints.push_back(constraint);
        limit_nodes.push_back(entry[side]);
      }
    }
  }

  // The metrics on the model: outputs it records, weightings its interval carries.
  for (std::size_t m = 0; m < study.metrics.size(); ++m) {
    const std::string problem = metric_problem(study.metrics[m], loaded);
    if (!problem.empty()) fail(path, where[m]["output"] ? where[m]["output"] : where[m], problem);
  }
  try {
    check_metrics_window(study.metrics_from, loaded.settings.t_end, "metrics_from");
  } catch (const std::invalid_argument& error) {
    const YAML::Node settings = root["settings"];
    fail(path, settings && settings["metrics_from"] ? settings["metrics_from"] : root,
         error.what());
  }
  // Limits in the unit the metric is recorded in (what metrics.csv holds).
  const CaseMetrics units(study, loaded, nullptr);
  for (std::size_t c = 0; c < optimization.constraints.size(); ++c) {
    DesignConstraint& constraint = optimization.constraints[c];
    const std::string unit = units.unit(constraint.metric);
    const MetricSpec& metric = study.metrics[constraint.metric];
    try {
      const Quantity scale = parse_unit(unit == "1" ? "" : unit);
      const Quantity limit = parse_quantity(constraint.limit_text);
      const bool bare = evaluate_expression_detailed(constraint.limit_text, {}).plain_number;
      if (bare && !scale.dimension.dimensionless()) {
        fail(path, limit_nodes[c],
             fmt::format("the limit '{}' on {} has no unit, and the metric is in {}: write the "
                         "unit",
                         constraint.limit_text, metric.name, unit));
      }
      if (limit.dimension != scale.dimension) {
        fail(path, limit_nodes[c],
             fmt::format("the limit '{}' on {} has dimension {}, but the metric is in {}",
                         constraint.limit_text, metric.name, limit.dimension.name(), unit));
      }
      constraint.limit = limit.value / scale.value;
    } catch (const UnitError& error) {
      fail(path, limit_nodes[c],
           fmt::format("the limit '{}' on {}: {}", constraint.limit_text, metric.name,
                       error.what()));
    } catch (const ExpressionError& error) {
      fail(path, limit_nodes[c],
           fmt::format("the limit '{}' on {}: {}", constraint.limit_text, metric.name,
                       error.what()));
    }
  }

  read_algorithm(path, root, study);
  if (const YAML::Node multistart = root["multistart"]) {
    optimization.multistart = whole_number(path, multistart, "'multistart'", 1, kMaxRuns);
  }
  std::size_t runs = static_cast<std::size_t>(optimization.multistart);
  for (const DesignVariable& variable : optimization.variables) {
    if (!variable.continuous()) runs *= variable.values.size();
    if (runs > kMaxRuns) {
      fail(path, variables,
           fmt::format("the enumerated values times 'multistart' give more than {} local "
                       "optimizations",
                       kMaxRuns));
    }
  }

  // The model loads at the start, at each variable's bounds and with each enumerated value.
  const Overrides start = start_overrides(study);
  probe(path, variables, study, start, "at the start");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const DesignVariable& variable = optimization.variables[i];
    if (variable.continuous()) {
      probe(path, entries[i].value["min"], study,
            with_value(start, variable, variable.text(variable.min)),
            fmt::format("'{}' at its min {}", variable.name, variable.text(variable.min)));
      probe(path, entries[i].value["max"], study,
            with_value(start, variable, variable.text(variable.max)),
            fmt::format("'{}' at its max {}", variable.name, variable.text(variable.max)));
      continue;
    }
    const YAML::Node listed = entries[i].value["choice"];
    for (std::size_t v = 0; v < variable.values.size(); ++v) {
      probe(path, listed ? listed[v] : entries[i].value, study,
            with_value(start, variable, variable.values[v]),
            fmt::format("'{}' = {}", variable.name, variable.values[v]));
    }
  }
}

}  // namespace study_detail

}  // namespace hpsim
