// Sensitivity studies (`kind: sensitivity`): one model, each listed parameter changed
// alone to a low and a high value, and a summary of the metrics' changes sorted by swing.
// The cases are those of a comparison study (variants of one model), so that running,
// resuming, sharding and merging them is the same machinery. See docs/studies.md.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <set>
#include <stdexcept>

#include "framework/analysis/metrics.hpp"
#include "framework/core/expression.hpp"
#include "framework/core/units.hpp"
#include "framework/io/csv_table.hpp"
#include "framework/netlist/netlist.hpp"
#include "study/case_metrics.hpp"
#include "study/study_detail.hpp"

namespace hpsim::study_detail {

namespace {

const std::set<std::string> kEntryKeys = {"set", "change", "low", "high"};

// A parameter entry as the study file gives it, before the model's values are known.
struct Entry {
  std::string name;
  YAML::Node key;
  std::vector<std::pair<std::string, YAML::Node>> parameters;  // --set names, where given
  // Undefined (false) unless the study file gives them.
  YAML::Node change{YAML::NodeType::Undefined};  // +-x %, or
  YAML::Node low{YAML::NodeType::Undefined};     // explicit values
  YAML::Node high{YAML::NodeType::Undefined};
};

std::string trimmed(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// `unit` when it is a unit of `dimension` ("6000 N*s/m" has one, "$k_s" none): the value
// in it, else std::nullopt.
std::optional<std::string> written_in(double value, const Dimension& dimension,
                                      const std::string& unit) {
  if (unit.empty() || unit == "1") {
    if (dimension.dimensionless()) return format_value(value);
    return std::nullopt;
  }
  try {
    const Quantity scale = parse_unit(unit);
    if (scale.dimension == dimension && scale.value != 0.0)
      return fmt::format("{} {}", format_value(value / scale.value), unit);
  } catch (const UnitError&) {
    // Not a plain unit ("* 30 mm" of "2 * 30 mm").
  }
  return std::nullopt;
}

// `value` (SI, of `dimension`) written in the unit of `text` when that is a number and a
// unit ("6000 N*s/m", "0.2 L"), else in the parameter's declared unit, else in SI base
// units.
std::string in_unit_of(double value, const Dimension& dimension, const ParameterLookup& lookup) {
  char* end = nullptr;
  (void)std::strtod(lookup.text.c_str(), &end);
  if (end != lookup.text.c_str()) {
    if (std::optional<std::string> text = written_in(value, dimension, trimmed(end))) return *text;
  }
  if (!lookup.unit.empty()) {
    if (std::optional<std::string> text = written_in(value, dimension, lookup.unit)) return *text;
  }
  if (dimension.dimensionless()) return format_value(value);
  return fmt::format("{} {}", format_value(value), dimension.to_string());
}

// How the summary shows a parameter's nominal value.
std::string nominal_of(const ParameterLookup& lookup) {
  return lookup.value ? in_unit_of(lookup.value->value, lookup.value->dimension, lookup)
                      : lookup.text;
}

// Texts of several parameters changed together: one when they agree.
std::string joined_distinct(const std::vector<std::string>& texts) {
  std::vector<std::string> distinct;
  for (const std::string& text : texts) {
    if (std::find(distinct.begin(), distinct.end(), text) == distinct.end())
      distinct.push_back(text);
  }
  return fmt::format("{}", fmt::join(distinct, ", "));
}

Entry read_entry(const std::string& path, const YAML::Node& key, const YAML::Node& value) {
  Entry entry;
  entry.name = scalar(path, key, "a parameter's name");
  entry.key.reset(key);
  check_folder_name(path, key, "a parameter name", entry.name);
  check_column_name(path, key, "a parameter name", entry.name);
  if (value.IsScalar()) {
    entry.parameters.emplace_back(entry.name, key);
    entry.change.reset(value);
    return entry;
  }
  if (!value.IsMap()) {
    fail(path, value,
         fmt::format("parameter '{}': give a change ('10 %') or a map {{low: ..., high: ...}} "
                     "(optionally with 'set: [names...]')",
                     entry.name));
  }
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (kEntryKeys.count(it->first.Scalar()) == 0) {
      fail(path, it->first,
           fmt::format("parameter '{}': unknown key '{}' (expected one of: change, low, high, "
                       "set)",
                       entry.name, it->first.Scalar()));
    }
  }
  // reset(), not =: assigning a Node writes into the node it refers to. A missing key
  // stays an undefined node.
  for (const auto& [key_name, member] :
       {std::pair{"change", &entry.change}, std::pair{"low", &entry.low},
        std::pair{"high", &entry.high}}) {
    if (const YAML::Node given = value[key_name]) member->reset(given);
  }
  if (entry.change && (entry.low || entry.high)) {
    fail(path, entry.low ? entry.low : entry.high,
         fmt::format("parameter '{}': give either 'change:' or 'low:' and 'high:', not both",
                     entry.name));
  }
  if (!entry.change && (!entry.low || !entry.high)) {
    fail(path, value,
         fmt::format("parameter '{}': '{}:' is missing (give 'change: 10 %', or both 'low:' "
                     "and 'high:')",
                     entry.name, entry.low ? "high" : "low"));
  }
  if (const YAML::Node set = value["set"]) {
    std::vector<YAML::Node> names;
    if (set.IsSequence()) {
      for (const YAML::Node& name : set) names.push_back(name);
    } else {
      names.push_back(set);
    }
    if (names.empty()) fail(path, set, fmt::format("parameter '{}': 'set:' is empty", entry.name));
    for (const YAML::Node& node : names) {
      const std::string name = scalar(path, node, "a 'set:' name");
      for (const auto& [earlier, earlier_node] : entry.parameters) {
        if (earlier == name) {
          fail(path, node,
               fmt::format("parameter '{}': 'set:' names '{}' twice (first at {})", entry.name,
                           name, located(path, earlier_node).to_string()));
        }
      }
      entry.parameters.emplace_back(name, node);
    }
  } else {
    entry.parameters.emplace_back(entry.name, key);
  }
  return entry;
}

// "10 %" -> 0.1: a percentage in (0, 100 %).
double read_change(const std::string& path, const Entry& entry) {
  const std::string text = scalar(path, entry.change, "a change");
  const std::string name = entry.name;
  if (text.find('%') == std::string::npos && text.find("percent") == std::string::npos) {
    fail(path, entry.change,
         fmt::format("parameter '{}': the change '{}' is not a percentage: write it as '10 %' "
                     "(-10 % on the low side, +10 % on the high side), or give {{low: ..., "
                     "high: ...}}",
                     name, text));
  }
  double change = 0.0;
  try {
    change = parse_value_as(text, "1");
  } catch (const UnitError& error) {
    fail(path, entry.change,
         fmt::format("parameter '{}': the change '{}': {}", name, text, error.what()));
  }
  if (change == 0.0) {
    fail(path, entry.change,
         fmt::format("parameter '{}': zero-width perturbation: a change of '{}' leaves it at its "
                     "nominal value",
                     name, text));
  }
  if (!(change > 0.0)) {
    fail(path, entry.change,
         fmt::format("parameter '{}': the change '{}' must be positive ('10 %' is -10 % on the "
                     "low side and +10 % on the high side)",
                     name, text));
  }
  if (!(change < 1.0)) {
    fail(path, entry.change,
         fmt::format("parameter '{}': a change of '{}' takes the low side to zero or through "
                     "it; give {{low: ..., high: ...}} for a change that large",
                     name, text));
  }
  return change;
}

// An explicit low or high value, against the nominal value of a parameter it sets: a
// number needs the nominal's dimension (and its unit), a word is left to the model.
void check_explicit(const std::string& path, const YAML::Node& node, const std::string& name,
                    const ParameterLookup& lookup) {
  const std::string text = node.Scalar();
  if (!lookup.value) return;
  const std::string nominal = nominal_of(lookup);
  EvaluatedExpression given;
  try {
    given = evaluate_expression_detailed(text, {});
  } catch (const ExpressionError& error) {
    fail(path, node,
         fmt::format("'{}' for '{}' is not a value: {} (its nominal value is {})", text, name,
                     error.what(), nominal));
  }
  const Dimension& expected = lookup.value->dimension;
  if (given.plain_number && !expected.dimensionless()) {
    fail(path, node,
         fmt::format("'{}' for '{}' has no unit, and its nominal value is {} ({}): write the "
                     "unit",
                     text, name, nominal, expected.to_string()));
  }
  if (given.quantity.dimension != expected) {
    fail(path, node,
         fmt::format("'{}' for '{}' has dimension {}, and its nominal value {} has {}", text, name,
                     given.quantity.dimension.to_string(), nominal, expected.to_string()));
  }
}

// The SI value of an explicit value, when it is a plain quantity.
std::optional<double> quantity_of(const std::string& text) {
  try {
    return evaluate_expression_detailed(text, {}).quantity.value;
  } catch (const ExpressionError&) {
    return std::nullopt;
  }
}

Perturbation perturbation_of(const std::string& path, const Entry& entry,
                             const std::vector<const ParameterLookup*>& lookups) {
  Perturbation perturbation;
  perturbation.name = entry.name;
  std::vector<std::string> nominals, lows, highs;
  for (std::size_t i = 0; i < entry.parameters.size(); ++i) {
    perturbation.parameters.push_back(entry.parameters[i].first);
    nominals.push_back(nominal_of(*lookups[i]));
  }
  perturbation.nominal_text = joined_distinct(nominals);
  if (entry.change) {
    const double change = read_change(path, entry);
    perturbation.change = change;
    for (std::size_t i = 0; i < entry.parameters.size(); ++i) {
      const std::string& name = entry.parameters[i].first;
      const ParameterLookup& lookup = *lookups[i];
      if (!lookup.value) {
        fail(path, entry.change,
             fmt::format("parameter '{}': a change of {} needs a numeric nominal value, and the "
                         "model gives it '{}': give {{low: ..., high: ...}} instead",
                         name, entry.change.Scalar(), lookup.text));
      }
      if (lookup.value->value == 0.0) {
        fail(path, entry.change,
             fmt::format("parameter '{}': zero-width perturbation: its nominal value is {}, and "
                         "{} of 0 is 0: give {{low: ..., high: ...}} instead",
                         name, nominals[i], entry.change.Scalar()));
      }
      const Quantity& nominal = *lookup.value;
      lows.push_back(in_unit_of(nominal.value * (1.0 - change), nominal.dimension, lookup));
      highs.push_back(in_unit_of(nominal.value * (1.0 + change), nominal.dimension, lookup));
      perturbation.low.emplace_back(name, lows.back());
      perturbation.high.emplace_back(name, highs.back());
    }
    perturbation.low_text = joined_distinct(lows);
    perturbation.high_text = joined_distinct(highs);
    return perturbation;
  }
  perturbation.low_text = scalar(path, entry.low, fmt::format("'{}': 'low'", entry.name));
  perturbation.high_text = scalar(path, entry.high, fmt::format("'{}': 'high'", entry.name));
  for (std::size_t i = 0; i < entry.parameters.size(); ++i) {
    const std::string& name = entry.parameters[i].first;
    check_explicit(path, entry.low, name, *lookups[i]);
    check_explicit(path, entry.high, name, *lookups[i]);
    perturbation.low.emplace_back(name, perturbation.low_text);
    perturbation.high.emplace_back(name, perturbation.high_text);
  }
  const std::optional<double> low = quantity_of(perturbation.low_text);
  const std::optional<double> high = quantity_of(perturbation.high_text);
  if (perturbation.low_text == perturbation.high_text || (low && high && *low == *high)) {
    fail(path, entry.high,
         fmt::format("parameter '{}': zero-width perturbation: low '{}' and high '{}' are the "
                     "same value",
                     entry.name, perturbation.low_text, perturbation.high_text));
  }
  return perturbation;
}

// The metrics and their window, checked on the baseline model: a mistake there is the
// study file's, found before any case runs.
void check_metrics(const YAML::Node& root, const std::string& path, const Study& study,
                   const Model& model) {
  const YAML::Node metrics = root["metrics"];
  for (std::size_t m = 0; m < study.metrics.size(); ++m) {
    const std::string problem = metric_problem(study.metrics[m], model);
    if (problem.empty()) continue;
    const YAML::Node entry = metrics[m];
    fail(path, entry["output"] ? entry["output"] : entry, problem);
  }
  try {
    check_metrics_window(study.metrics_from, model.settings.t_end, "metrics_from");
  } catch (const std::invalid_argument& error) {
    const YAML::Node settings = root["settings"];
    fail(path, settings && settings["metrics_from"] ? settings["metrics_from"] : root,
         error.what());
  }
}

}  // namespace

std::string unknown_parameter_message(const Study& study, const VariantSpec& baseline,
                                      const std::string& name) {
  LoadOptions probe = baseline_options(study, baseline);
  probe.overrides.emplace_back(name, "0");
  try {
    (void)load_model(study.model_path(baseline), probe);
  } catch (const ModelError& error) {
    if (error.where().file.rfind("--set " + name + "=", 0) == 0) return error.message();
  }
  return fmt::format("the model has no parameter '{}'", name);
}

void read_sensitivity(const YAML::Node& root, const std::string& path, Study& study) {
  const YAML::Node model = root["model"];
  if (!model) {
    fail(path, root,
         "a sensitivity study needs 'model:', the model file whose parameters it changes");
  }
  VariantSpec baseline{Study::kBaselineCase, scalar(path, model, "'model'"),
                       read_overrides(path, root["set"])};
  check_model_exists(path, model, study, baseline);
  const YAML::Node parameters = root["parameters"];
  if (!parameters || !parameters.IsMap() || parameters.size() == 0) {
    fail(path, parameters ? parameters : root,
         "'parameters:' must be a map of parameter: change ('c_us: 10 %') or {low: ..., "
         "high: ...}");
  }
  std::vector<Entry> entries;
  std::vector<std::string> names;
  for (auto it = parameters.begin(); it != parameters.end(); ++it) {
    entries.push_back(read_entry(path, it->first, it->second));
    for (const auto& [name, node] : entries.back().parameters) names.push_back(name);
  }
  std::vector<ParameterLookup> lookups;
  const Model loaded = load_baseline(path, model, study, baseline, names, lookups);
  check_metrics(root, path, study, loaded);
  study.variants.push_back(baseline);
  std::size_t next = 0;
  for (const Entry& entry : entries) {
    std::vector<const ParameterLookup*> own;
    for (const auto& [name, node] : entry.parameters) {
      const ParameterLookup& lookup = lookups[next++];
      if (!lookup.found) {
        fail(path, node,
             fmt::format("unknown parameter '{}' in {}: {}", name, study.model_path(baseline),
                         unknown_parameter_message(study, baseline, name)));
      }
      own.push_back(&lookup);
    }
    Perturbation perturbation = perturbation_of(path, entry, own);
    for (const auto& [suffix, overrides] :
         {std::pair{"__low", &perturbation.low}, std::pair{"__high", &perturbation.high}}) {
      VariantSpec side{perturbation.name + suffix, baseline.model, baseline.overrides};
      side.overrides.insert(side.overrides.end(), overrides->begin(), overrides->end());
      study.variants.push_back(std::move(side));
    }
    study.perturbations.push_back(std::move(perturbation));
  }
}

namespace {

std::string exact(double value) { return std::isfinite(value) ? format_value(value) : "n/a"; }
std::string brief(double value) {
  return std::isfinite(value) ? fmt::format("{:.4g}", value) : "n/a";
}
std::string brief_swing(double swing, double percent) {
  if (!std::isfinite(swing)) return "n/a";
  return std::isfinite(percent) ? fmt::format("{:.4g} ({:.2f} %)", swing, percent)
                                : fmt::format("{:.4g}", swing);
}
std::string brief_change(double change, double percent) {
  if (!std::isfinite(change)) return "n/a";
  return std::isfinite(percent) ? fmt::format("{:+.4g} ({:+.2f} %)", change, percent)
                                : fmt::format("{:+.4g}", change);
}

// One parameter's effect on one metric.
struct Effect {
  double baseline, low, high;

  double change_low() const { return low - baseline; }
  double change_high() const { return high - baseline; }
  // The extent of the tornado's bar: the largest less the smallest of the three.
  double swing() const {
    if (std::isnan(baseline) || std::isnan(low) || std::isnan(high)) return std::nan("");
    return std::max({baseline, low, high}) - std::min({baseline, low, high});
  }
  double percent(double change) const { return change / std::fabs(baseline) * 100.0; }
};

// The `--set` names of a parameter, the first and the last of a long list.
std::string names_text(const std::vector<std::string>& names) {
  if (names.size() <= 2) return fmt::format("{}", fmt::join(names, ", "));
  return fmt::format("{}, ..., {} ({} names)", names.front(), names.back(), names.size());
}

std::string side_text(const Perturbation& perturbation, const std::string& value, double sign) {
  if (!perturbation.change) return value;
  return fmt::format("{} ({:+g} %)", value, sign * *perturbation.change * 100.0);
}

}  // namespace

std::pair<std::string, std::string> sensitivity_summary(const Study& study,
                                                        const StudyResults& results) {
  const std::vector<Perturbation>& perturbations = study.perturbations;
  const VariantSpec& baseline = study.variants.front();
  auto effect = [&](std::size_t parameter, std::size_t metric) {
    const int low = static_cast<int>(1 + 2 * parameter);
    return Effect{results.value(0, 0, metric), results.value(0, low, metric),
                  results.value(0, low + 1, metric)};
  };
  std::string csv =
      "metric,unit,parameter,nominal,low,high,baseline,value_low,value_high,change_low,"
      "change_high,change_low_pct,change_high_pct,swing,swing_pct\n";
  std::string markdown = fmt::format("# Sensitivity study {}\n\n", study.name);
  std::vector<std::string> set;
  for (const auto& [name, value] : baseline.overrides) set.push_back(name + "=" + value);
  markdown += fmt::format(
      "Model `{}`{}. Each parameter is changed alone to its low and its high value, the others "
      "staying at the baseline. Change: value - baseline, and in % of |baseline|. Swing: the "
      "largest less the smallest of the baseline, low and high values; each table is sorted "
      "by it, largest first.\n\n",
      baseline.model, set.empty() ? "" : fmt::format(" with {}", fmt::join(set, ", ")));
  markdown += "| parameter | sets | nominal | low | high |\n|---|---|---|---|---|\n";
  for (const Perturbation& perturbation : perturbations) {
    markdown += fmt::format("| {} | {} | {} | {} | {} |\n", perturbation.name,
                            names_text(perturbation.parameters), perturbation.nominal_text,
                            side_text(perturbation, perturbation.low_text, -1.0),
                            side_text(perturbation, perturbation.high_text, 1.0));
  }
  for (std::size_t m = 0; m < study.metrics.size(); ++m) {
    const std::string& unit = results.units[m];
    std::vector<std::size_t> order(perturbations.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    // Largest swing first; a parameter without one (a case without a result) last.
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const double first = effect(a, m).swing(), second = effect(b, m).swing();
      if (std::isnan(second)) return !std::isnan(first);
      return first > second;
    });
    const double base = results.value(0, 0, m);
    markdown += fmt::format(
        "\n## {} [{}]\n\nBaseline: {} {}.\n\n"
        "| parameter | low | high | at low | at high | change at low | change at high | "
        "swing |\n|---|---|---|---:|---:|---:|---:|---:|\n",
        study.metrics[m].name, unit, brief(base), unit);
    for (std::size_t p : order) {
      const Perturbation& perturbation = perturbations[p];
      const Effect e = effect(p, m);
      csv += fmt::format(
          "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", study.metrics[m].name, csv_field(unit),
          perturbation.name, csv_field(perturbation.nominal_text), csv_field(perturbation.low_text),
          csv_field(perturbation.high_text), exact(e.baseline), exact(e.low), exact(e.high),
          exact(e.change_low()), exact(e.change_high()), exact(e.percent(e.change_low())),
          exact(e.percent(e.change_high())), exact(e.swing()), exact(e.percent(e.swing())));
      markdown +=
          fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", perturbation.name,
                      perturbation.low_text, perturbation.high_text, brief(e.low), brief(e.high),
                      brief_change(e.change_low(), e.percent(e.change_low())),
                      brief_change(e.change_high(), e.percent(e.change_high())),
                      brief_swing(e.swing(), e.percent(e.swing())));
    }
  }
  std::vector<std::string> idle;
  for (std::size_t p = 0; p < perturbations.size(); ++p) {
    bool changed = false;
    for (std::size_t m = 0; m < study.metrics.size(); ++m) {
      const Effect e = effect(p, m);
      changed = changed || !(e.low == e.baseline && e.high == e.baseline);
    }
    if (!changed) idle.push_back(perturbations[p].name);
  }
  if (!idle.empty()) {
    markdown +=
        "\n## Parameters that changed nothing\n\nTheir low and high values give exactly the "
        "baseline's metrics. Is the parameter used? A model parameter that the model does not "
        "pass on to a subsystem changes nothing.\n\n";
    for (const std::string& name : idle) markdown += "- " + name + "\n";
  }
  markdown += notes_markdown(results);
  return {csv, markdown};
}

}  // namespace hpsim::study_detail
