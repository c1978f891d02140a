#include "study/study.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "framework/assembly/system.hpp"
#include "framework/core/interruption.hpp"
#include "framework/core/suggest.hpp"
#include "framework/core/units.hpp"
#include "framework/core/yaml_text.hpp"
#include "framework/io/csv_table.hpp"
#include "framework/io/output_file.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "study/case_metrics.hpp"
#include "study/study_detail.hpp"

namespace hpsim {

namespace study_detail {

SourceLocation located(const std::string& file, const YAML::Node& node) {
  if (!node.IsDefined()) return SourceLocation{file, 0, 0};  // a missing key has no mark
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? SourceLocation{file, 0, 0}
                        : SourceLocation{file, mark.line + 1, mark.column + 1};
}

[[noreturn]] void fail(const std::string& file, const YAML::Node& node,
                       const std::string& message) {
  throw ModelError(located(file, node), message);
}

std::string scalar(const std::string& file, const YAML::Node& node, const std::string& what) {
  if (!node || !node.IsScalar()) fail(file, node, what + " must be a value");
  return node.Scalar();
}

Overrides read_overrides(const std::string& file, const YAML::Node& node) {
  Overrides overrides;
  if (!node) return overrides;
  if (!node.IsMap()) fail(file, node, "'set:' must be a map of parameter: value");
  for (auto it = node.begin(); it != node.end(); ++it) {
    overrides.emplace_back(it->first.Scalar(), scalar(file, it->second, "a 'set:' value"));
  }
  return overrides;
}

namespace {

bool has_control_character(const std::string& name) {
  return std::any_of(name.begin(), name.end(),
                     [](unsigned char c) { return c < 0x20 || c == 0x7f; });
}

}  // namespace

// Variant and metric names head columns of summary.csv and summary.md: a comma or quote
// would shift the CSV's columns, a '|' the tables'.
void check_column_name(const std::string& file, const YAML::Node& node, const std::string& what,
                       const std::string& name) {
  if (name.empty() || has_control_character(name) ||
      name.find_first_of(",\"|") != std::string::npos) {
    fail(file, node,
         fmt::format("{} '{}' must be a non-empty name without ',', '\"', '|' or control "
                     "characters (it heads a column of the summary)",
                     what, name));
  }
}

// Variant and study names name folders: a '/' or '..' would write outside the results
// folder.
void check_folder_name(const std::string& file, const YAML::Node& node, const std::string& what,
                       const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      has_control_character(name)) {
    fail(file, node,
         fmt::format("{} '{}' must be a single folder name, not a path: no '/', not '.' or "
                     "'..', no control characters (it names the results folders)",
                     what, name));
  }
}

void check_model_exists(const std::string& file, const YAML::Node& node, const Study& study,
                        const VariantSpec& variant) {
  std::error_code missing;  // a name too long for the file system is an error, not a throw
  if (!std::filesystem::is_regular_file(study.model_path(variant), missing)) {
    fail(file, node, fmt::format("model file '{}' does not exist", study.model_path(variant)));
  }
}

std::string format_value(double value) { return fmt::format("{:.10g}", value); }

std::string shown(double value) { return std::isnan(value) ? "n/a" : format_value(value); }

// summary.md is read by people: 4 significant digits (summary.csv keeps them all).
std::string shown_to_read(double value) {
  return std::isnan(value) ? "n/a" : fmt::format("{:.4g}", value);
}

}  // namespace study_detail

using study_detail::check_column_name;
using study_detail::check_folder_name;
using study_detail::check_model_exists;
using study_detail::computes_statistic;
using study_detail::fail;
using study_detail::format_value;
using study_detail::located;
using study_detail::read_overrides;
using study_detail::scalar;
using study_detail::shown_to_read;
using study_detail::statistic_names;

namespace {

// The scalar at `key` of map `entry`; a missing key is an error located at the entry.
std::string required(const std::string& file, const YAML::Node& entry, const std::string& key,
                     const std::string& what) {
  const YAML::Node node = entry[key];
  if (!node.IsDefined()) fail(file, entry, fmt::format("{} is missing ('{}:')", what, key));
  return scalar(file, node, what);
}

}  // namespace

MetricSpec study_detail::read_metric(const std::string& file, const YAML::Node& entry) {
  if (!entry.IsMap()) fail(file, entry, "a metric must be a map {output: ..., statistic: ...}");
  MetricSpec metric;
  metric.output = required(file, entry, "output", "a metric's 'output'");
  metric.statistic = entry["statistic"] ? required(file, entry, "statistic", "'statistic'") : "rms";
  if (!computes_statistic(metric.statistic)) {
    const std::vector<std::string>& known = statistic_names();
    fail(file, entry["statistic"],
         fmt::format("unknown statistic '{}'{} (known: {}, or any percentile p1 to p99)",
                     metric.statistic, did_you_mean(metric.statistic, known),
                     fmt::join(known, ", ")));
  }
  metric.name = entry["name"] ? required(file, entry, "name", "'name'")
                              : metric.output + "_" + metric.statistic;
  check_column_name(file, entry["name"] ? entry["name"] : entry, "a metric name", metric.name);
  try {
    if (entry["period"]) metric.period = parse_value_as(entry["period"].Scalar(), "s");
    if (entry["velocity"]) metric.velocity = parse_value_as(entry["velocity"].Scalar(), "m/s");
  } catch (const UnitError& error) {
    fail(file, entry, fmt::format("metric '{}': {}", metric.name, error.what()));
  }
  if (metric.statistic.rfind("loop_", 0) == 0 && !(metric.period > 0)) {
    fail(file, entry, fmt::format("metric '{}': loop statistics need a 'period'", metric.name));
  }
  if (entry["better"]) {
    const std::string better = required(file, entry, "better", "'better'");
    if (better != "lower" && better != "higher")
      fail(file, entry["better"], "'better' is lower or higher");
    metric.lower_is_better = better == "lower";
  }
  return metric;
}

int study_detail::closing_status(const std::function<int()>& finish) {
  try {
    return finish();
  } catch (const InterruptedError& error) {
    std::cerr << "hpsim: " << error.what() << "; no summary was written\n";
    return 128 + interruption_signal();
  } catch (const std::exception& error) {
    std::cerr << "hpsim: error: " << error.what() << "\n";
    return 1;
  }
}

LoadOptions study_detail::baseline_options(const Study& study, const VariantSpec& baseline) {
  LoadOptions options;
  options.overrides = baseline.overrides;
  options.t_end = study.t_end;
  return options;
}

Model study_detail::load_baseline(const std::string& file, const YAML::Node& model_node,
                                  const Study& study, const VariantSpec& baseline,
                                  const std::vector<std::string>& names,
                                  std::vector<ParameterLookup>& lookups) {
  try {
    return load_model_with_lookups(study.model_path(baseline), baseline_options(study, baseline),
                                   names, lookups);
  } catch (const ModelError& error) {
    fail(file, model_node,
         fmt::format("the model does not load{}: {}",
                     baseline.overrides.empty() ? "" : " with the study's 'set:'", error.what()));
  }
}

std::string study_detail::slug(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') {
      out += c;
    } else if (c != ' ') {
      out += '_';
    }
  }
  return out;
}

using study_detail::slug;

std::string study_detail::repeat_suffix(const Study& study, int repeat) {
  if (study.repeats.first.empty()) return "";
  return "__" + slug(study.repeats.first) + "_" + slug(study.repeats.second[repeat]);
}

std::vector<std::pair<std::string, std::vector<std::string>>> study_detail::read_lists(
    const std::string& file, const YAML::Node& node, const std::string& what) {
  std::vector<std::pair<std::string, std::vector<std::string>>> lists;
  if (!node) return lists;
  if (!node.IsMap())
    fail(file, node, fmt::format("'{}:' must be a map of parameter: [values]", what));
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->second.IsSequence() || it->second.size() == 0) {
      fail(file, it->second,
           fmt::format("'{}' values must be a non-empty list", it->first.Scalar()));
    }
    const std::string key = it->first.Scalar();
    std::vector<std::string> values;
    // Each value names case folders: two that give the same folder name would overwrite
    // each other's results. Folder name -> the first value giving it and where it is.
    std::map<std::string, std::pair<std::string, SourceLocation>> folders;
    // A copy: `it->second` lives in a temporary that a range-for would outlive.
    const YAML::Node list = it->second;
    for (const YAML::Node& node : list) {
      const std::string value = scalar(file, node, "a value");
      const auto [first, inserted] =
          folders.emplace(slug(value), std::pair{value, located(file, node)});
      if (!inserted && first->second.first == value) {
        fail(file, node,
             fmt::format("'{}' lists '{}' twice (first at {})", key, value,
                         first->second.second.to_string()));
      }
      if (!inserted) {
        fail(file, node,
             fmt::format("'{}': the values '{}' (at {}) and '{}' give the same case folder "
                         "name (only letters, digits, '.' and '-' are kept): make them differ",
                         key, first->second.first, first->second.second.to_string(), value));
      }
      values.push_back(value);
    }
    lists.emplace_back(key, values);
  }
  return lists;
}

namespace {

// The product, or std::nullopt when it does not fit in std::size_t.
std::optional<std::size_t> product(const std::vector<std::size_t>& factors) {
  std::size_t result = 1;
  for (const std::size_t factor : factors) {
    if (factor != 0 && result > std::numeric_limits<std::size_t>::max() / factor) {
      return std::nullopt;
    }
    result *= factor;
  }
  return result;
}

std::vector<std::size_t> sweep_sizes(const Study& study) {
  std::vector<std::size_t> sizes;
  for (const auto& [name, values] : study.sweep) sizes.push_back(values.size());
  return sizes;
}

std::size_t repeat_count(const Study& study) {
  return study.repeats.first.empty() ? 1 : study.repeats.second.size();
}

// variants x points x repeats, std::nullopt when it does not fit in std::size_t.
std::optional<std::size_t> count_cases(const Study& study) {
  const std::optional<std::size_t> points = product(sweep_sizes(study));
  if (!points) return std::nullopt;
  return product({study.variants.size(), *points, repeat_count(study)});
}

[[noreturn]] void too_many_cases(const Study& study) {
  throw std::length_error(
      fmt::format("study '{}' has more than {} cases", study.name, Study::kMaxCases));
}

}  // namespace

std::size_t Study::case_count() const {
  const std::optional<std::size_t> count = count_cases(*this);
  if (!count || *count > kMaxCases) too_many_cases(*this);
  return *count;
}

int Study::points() const {
  const std::optional<std::size_t> count = product(sweep_sizes(*this));
  if (!count || *count > kMaxCases) too_many_cases(*this);
  return static_cast<int>(*count);
}

std::vector<StudyCase> Study::cases() const {
  std::vector<StudyCase> result;
  result.reserve(case_count());
  const int point_count = points();
  const int repeats_count = static_cast<int>(repeat_count(*this));
  for (std::size_t v = 0; v < variants.size(); ++v) {
    for (int point = 0; point < point_count; ++point) {
      throw_if_interrupted("while listing the study's cases");
      for (int repeat = 0; repeat < repeats_count; ++repeat) {
        StudyCase study_case;
        study_case.variant = static_cast<int>(v);
        study_case.point = point;
        study_case.repeat = repeat;
        study_case.name = variants[v].name;
        study_case.overrides = variants[v].overrides;
        int index = point;
        for (auto it = sweep.rbegin(); it != sweep.rend(); ++it) {
          const std::string& value = it->second[index % it->second.size()];
          index /= static_cast<int>(it->second.size());
          study_case.overrides.emplace_back(it->first, value);
        }
        if (!sweep.empty()) study_case.name += "__" + slug(point_label(point));
        if (!repeats.first.empty()) {
          study_case.overrides.emplace_back(repeats.first, repeats.second[repeat]);
          study_case.name += study_detail::repeat_suffix(*this, repeat);
        }
        result.push_back(std::move(study_case));
      }
    }
  }
  return result;
}

std::string Study::point_label(int point) const {
  std::vector<std::string> parts;
  int index = point;
  for (auto it = sweep.rbegin(); it != sweep.rend(); ++it) {
    parts.insert(parts.begin(), it->first + "=" + it->second[index % it->second.size()]);
    index /= static_cast<int>(it->second.size());
  }
  std::string label;
  for (const std::string& part : parts) label += (label.empty() ? "" : ",") + part;
  return label;
}

std::string Study::model_path(const VariantSpec& variant) const {
  const std::filesystem::path path = variant.model;
  return path.is_absolute()
             ? path.string()
             : (std::filesystem::path(file).parent_path() / path).lexically_normal().string();
}

namespace {
Study study_from_yaml(const YAML::Node& root, const std::string& path);
}  // namespace

Study load_study(const std::string& path) {
  return study_from_yaml(parse_yaml_file(path, "study"), path);
}

Study load_study_from_string(const std::string& text, const std::string& path) {
  return study_from_yaml(parse_yaml(text, path), path);
}

namespace {

// Longest folder name most file systems take (NAME_MAX).
constexpr std::size_t kMaxFolderName = 255;

// Refuses studies too large to run, counted before any case is built, and cases that would
// share a folder or have a name no file system takes.
void check_cases(const std::string& path, const YAML::Node& root, const Study& study) {
  const YAML::Node sweep = root["sweep"];
  const YAML::Node at = sweep                ? sweep
                        : root["repeats"]    ? root["repeats"]
                        : root["parameters"] ? root["parameters"]
                                             : root["variants"];
  const std::optional<std::size_t> count = count_cases(study);
  if (!count || *count > Study::kMaxCases) {
    const std::vector<std::size_t> sizes = sweep_sizes(study);
    const std::optional<std::size_t> points = product(sizes);
    const auto counted = [](std::size_t count, const char* what) {
      return fmt::format("{} {}{}", count, what, count == 1 ? "" : "s");
    };
    std::string factors = counted(study.variants.size(), "variant");
    if (!sizes.empty()) {
      factors +=
          fmt::format(" x {} sweep points ({})",
                      points ? std::to_string(*points) : "more than 2^64", fmt::join(sizes, " x "));
    }
    if (!study.repeats.first.empty()) factors += " x " + counted(repeat_count(study), "repeat");
    fail(path, at,
         fmt::format("the study has {} cases ({}); at most {} can run: split it into smaller "
                     "studies",
                     count ? std::to_string(*count) : "more than 2^64", factors, Study::kMaxCases));
  }
  std::unordered_set<std::string> folders;
  for (const StudyCase& study_case : study.cases()) {
    if (study_case.name.size() > kMaxFolderName) {
      fail(path, at,
           fmt::format("case folder name '{}' has {} characters, more than the {} a file "
                       "system takes: use shorter variant names, parameter names or values",
                       study_case.name, study_case.name.size(), kMaxFolderName));
    }
    if (!folders.insert(study_case.name).second) {
      fail(path, at,
           fmt::format("two cases would share the folder 'cases/{}' (folder names keep only "
                       "letters, digits, '.' and '-' of the values): make the values differ",
                       study_case.name));
    }
  }
}

// The keys each kind of study takes.
const std::set<std::string> kCommonKeys = {"study", "description", "kind", "metrics", "settings"};
const std::set<std::string> kComparisonKeys = {"variants", "baseline", "sweep", "repeats"};
const std::set<std::string> kSensitivityKeys = {"model", "set", "parameters"};
const std::set<std::string> kOptimizeKeys = {"model",  "set",       "variables",   "objective",
                                             "robust", "algorithm", "constraints", "multistart"};

const std::set<std::string>& keys_of(StudyKind kind) {
  switch (kind) {
    case StudyKind::kSensitivity:
      return kSensitivityKeys;
    case StudyKind::kOptimize:
      return kOptimizeKeys;
    case StudyKind::kComparison:
      break;
  }
  return kComparisonKeys;
}

std::string listed(const std::set<std::string>& first, const std::set<std::string>& second) {
  std::vector<std::string> keys(first.begin(), first.end());
  keys.insert(keys.end(), second.begin(), second.end());
  return fmt::format("{}", fmt::join(keys, ", "));
}

StudyKind read_kind(const YAML::Node& root, const std::string& path) {
  const YAML::Node kind = root["kind"];
  if (!kind) return StudyKind::kComparison;
  const std::string text = scalar(path, kind, "'kind'");
  if (text == "comparison") return StudyKind::kComparison;
  if (text == "sensitivity") return StudyKind::kSensitivity;
  if (text == "optimize") return StudyKind::kOptimize;
  fail(path, kind,
       fmt::format("unknown study kind '{}' (known: comparison, sensitivity, optimize)", text));
}

// Every key belongs to the study's kind; one of another kind is named as such.
void check_keys(const YAML::Node& root, const std::string& path, StudyKind kind) {
  const std::set<std::string>& own = keys_of(kind);
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (kCommonKeys.count(key) != 0 || own.count(key) != 0) continue;
    if (kComparisonKeys.count(key) != 0) {
      fail(path, it->first,
           fmt::format("'{}:' belongs to a comparison study; this one ({}) takes one 'model:' "
                       "(with its 'set:')",
                       key,
                       kind == StudyKind::kSensitivity ? "kind: sensitivity" : "kind: optimize"));
    }
    if (kOptimizeKeys.count(key) != 0 && kSensitivityKeys.count(key) == 0) {
      fail(path, it->first,
           fmt::format("'{}:' belongs to an optimization study: add 'kind: optimize'", key));
    }
    if (kSensitivityKeys.count(key) != 0) {
      fail(path, it->first,
           kind == StudyKind::kComparison
               ? fmt::format("'{}:' belongs to a sensitivity study: add 'kind: "
                             "sensitivity' (a comparison study takes 'variants:')",
                             key)
               : fmt::format("'{}:' belongs to a sensitivity study: add 'kind: sensitivity'", key));
    }
    fail(path, it->first,
         fmt::format("unknown key '{}' (expected one of: {})", key, listed(kCommonKeys, own)));
  }
}

void read_variants(const YAML::Node& root, const std::string& path, Study& study) {
  const YAML::Node variants = root["variants"];
  if (!variants || !variants.IsSequence() || variants.size() == 0) {
    fail(path, variants ? variants : root, "'variants:' must be a list of {name, model, set}");
  }
  std::map<std::string, SourceLocation> names;
  for (const YAML::Node& entry : variants) {
    if (!entry.IsMap()) fail(path, entry, "a variant must be a map {name: ..., model: ...}");
    VariantSpec variant{required(path, entry, "name", "a variant's 'name'"),
                        required(path, entry, "model", "a variant's 'model'"),
                        read_overrides(path, entry["set"])};
    check_folder_name(path, entry["name"], "a variant name", variant.name);
    check_column_name(path, entry["name"], "a variant name", variant.name);
    const auto [first, inserted] = names.emplace(variant.name, located(path, entry["name"]));
    if (!inserted) {
      fail(path, entry["name"],
           fmt::format("duplicate variant name '{}' (first at {})", variant.name,
                       first->second.to_string()));
    }
    check_model_exists(path, entry["model"], study, variant);
    study.variants.push_back(std::move(variant));
  }
  if (const YAML::Node baseline = root["baseline"]) {
    const std::string name = scalar(path, baseline, "'baseline'");
    int index = -1;
    for (std::size_t v = 0; v < study.variants.size(); ++v) {
      if (study.variants[v].name == name) index = static_cast<int>(v);
    }
    if (index < 0) fail(path, baseline, fmt::format("baseline '{}' is not a variant", name));
    study.baseline = index;
  }
  study.sweep = study_detail::read_lists(path, root["sweep"], "sweep");
  const auto repeats = study_detail::read_lists(path, root["repeats"], "repeats");
  if (repeats.size() > 1) fail(path, root["repeats"], "'repeats:' takes one parameter (e.g. seed)");
  if (!repeats.empty()) study.repeats = repeats.front();
}

Study study_from_yaml(const YAML::Node& root, const std::string& path) {
  if (!root.IsMap()) fail(path, root, "a study must be a YAML map with 'variants:' and 'metrics:'");
  // yaml-cpp keeps both of two equal keys and a lookup sees the first, while iterating
  // sees both: a repeated sweep key would be swept twice.
  reject_duplicate_keys(root, path, "study");
  Study study;
  study.file = path;
  study.kind = read_kind(root, path);
  check_keys(root, path, study.kind);
  if (const YAML::Node name = root["study"]) {
    study.name = scalar(path, name, "'study'");
    check_folder_name(path, name, "the study name", study.name);
  } else {
    study.name = std::filesystem::path(path).stem().string();
  }
  const YAML::Node metrics = root["metrics"];
  // An optimization's objective and constraints are metrics of their own; more are optional.
  if ((study.kind != StudyKind::kOptimize || metrics) &&
      (!metrics || !metrics.IsSequence() || metrics.size() == 0)) {
    fail(path, metrics ? metrics : root, "'metrics:' must be a list of {output, statistic}");
  }
  std::set<std::string> metric_names;
  if (metrics) {
    for (const YAML::Node& entry : metrics) {
      study.metrics.push_back(study_detail::read_metric(path, entry));
      if (!metric_names.insert(study.metrics.back().name).second) {
        fail(path, entry, fmt::format("duplicate metric name '{}'", study.metrics.back().name));
      }
    }
  }
  if (const YAML::Node settings = root["settings"]) {
    if (!settings.IsMap())
      fail(path, settings, "'settings:' must be a map, e.g. {t_end: 20 s, metrics_from: 1 s}");
    for (auto it = settings.begin(); it != settings.end(); ++it) {
      const std::string key = it->first.Scalar();
      try {
        if (key == "t_end") {
          study.t_end = parse_value_as(it->second.Scalar(), "s");
        } else if (key == "metrics_from") {
          study.metrics_from = parse_value_as(it->second.Scalar(), "s");
        } else if (key == "max_wall") {
          study.max_wall = parse_value_as(it->second.Scalar(), "s");
          if (!(study.max_wall > 0.0)) fail(path, it->second, "'max_wall' must be > 0");
        } else {
          fail(path, it->first,
               fmt::format("unknown setting '{}' (known: t_end, metrics_from, max_wall)", key));
        }
      } catch (const UnitError& error) {
        fail(path, it->second, fmt::format("setting '{}': {}", key, error.what()));
      }
    }
  }
  // After the metrics and settings: a sensitivity study checks its metrics on its model.
  if (study.kind == StudyKind::kSensitivity) {
    study_detail::read_sensitivity(root, path, study);
  } else if (study.kind == StudyKind::kOptimize) {
    study_detail::read_optimization(root, path, study);
    return study;  // its cases are the optimizer's to choose
  } else {
    read_variants(root, path, study);
  }
  check_cases(path, root, study);
  return study;
}
}  // namespace

std::string case_folder(const std::string& directory, const StudyCase& study_case) {
  return (std::filesystem::path(directory) / "cases" / study_case.name).string();
}

void load_variant_plugins(const Study& study) {
  for (const VariantSpec& variant : study.variants) {
    throw_if_interrupted("while loading the variants' plugins");
    LoadOptions options;
    options.overrides = variant.overrides;
    try {
      (void)load_model(study.model_path(variant), options);
    } catch (const InterruptedError&) {
      throw;
    } catch (const std::exception&) {
      // Its cases fail with this error, each in its own folder.
    }
  }
}

namespace {

void remove_file(const std::filesystem::path& file) {
  std::error_code error;
  std::filesystem::remove(file, error);
  if (error) {
    throw OutputError(fmt::format("cannot remove '{}': {}", file.string(), error.message()));
  }
}

}  // namespace

CaseResult run_case(const Study& study, const StudyCase& study_case, const std::string& directory) {
  const std::filesystem::path folder = case_folder(directory, study_case);
  CaseResult result;
  try {
    create_output_folder(folder.string());
    remove_file(folder / "error.txt");
    LoadOptions options;
    options.overrides = study_case.overrides;
    options.t_end = study.t_end;
    if (study.max_wall > 0.0) options.max_wall = study.max_wall;
    options.strict = study.strict;
    const Model model = load_model(study.model_path(study.variants[study_case.variant]), options);
    study_detail::check_metrics_before_run(study, model);
    System system(model);
    CsvRecorder csv((folder / "result.csv").string(), model.outputs);
    study_detail::CaseMetrics metrics(study, model, &csv);
    const SolverStatistics statistics = simulate(system, model.settings, metrics);
    csv.commit();
    result.warnings = summarize_warnings(statistics);
    // Written before metrics.csv, which is what marks the case complete.
    if (result.warnings.empty()) {
      remove_file(folder / "warnings.txt");
    } else {
      write_file_atomically((folder / "warnings.txt").string(),
                            fmt::format("{}\n", fmt::join(result.warnings, "\n")));
    }
    std::string text = "metric,unit,value\n";
    for (std::size_t m = 0; m < study.metrics.size(); ++m) {
      result.values.push_back(metrics.value(m));
      result.units.push_back(metrics.unit(m));
      text += fmt::format("{},{},{}\n", csv_field(study.metrics[m].name),
                          csv_field(result.units.back()), format_value(result.values.back()));
    }
    write_file_atomically((folder / "metrics.csv").string(), text);
    result.ok = true;
  } catch (const InterruptedError&) {
    throw;  // not the case's failure: the batch stops
  } catch (const std::exception& error) {
    result.ok = false;
    result.error = error.what();
    try {
      // error.txt first: it is what read_case() looks at first.
      write_file_atomically((folder / "error.txt").string(), result.error + "\n");
      remove_file(folder / "metrics.csv");
    } catch (const std::exception& also) {
      // The folder holds no record of the failure (a full disk): the case reads as not
      // run, and the batch reports both errors.
      result.error += fmt::format(" (and recording this failed too: {})", also.what());
    }
  }
  return result;
}

namespace {

// The whole file; std::nullopt when it does not exist (or cannot be opened).
std::optional<std::string> read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

CaseResult damaged(const std::filesystem::path& file, int line, const std::string& what) {
  CaseResult result;
  result.damaged = true;
  result.error = line > 0 ? fmt::format("{}:{}: {}", file.string(), line, what)
                          : fmt::format("{}: {}", file.string(), what);
  return result;
}

// Every file hpsim writes ends in a newline; one that does not was cut short.
bool complete(const std::string& text) { return !text.empty() && text.back() == '\n'; }

}  // namespace

std::optional<CaseResult> read_case(const Study& study, const StudyCase& study_case,
                                    const std::string& directory) {
  const std::filesystem::path folder = case_folder(directory, study_case);
  const char* const kCutShort = "cut short (no newline at the end): the case has to run again";
  if (const std::optional<std::string> error = read_text(folder / "error.txt")) {
    if (!complete(*error)) return damaged(folder / "error.txt", 0, kCutShort);
    CaseResult result;
    result.error = error->substr(0, error->find('\n'));
    return result;
  }
  const std::filesystem::path file = folder / "metrics.csv";
  const std::optional<std::string> text = read_text(file);
  if (!text) return std::nullopt;
  if (!complete(*text)) return damaged(file, 0, kCutShort);
  std::istringstream lines(*text);
  CsvReader reader(lines);
  CsvRow row;
  const std::vector<std::string> header = {"metric", "unit", "value"};
  if (!reader.next(row) || row.fields != header) {
    return damaged(file, 1,
                   fmt::format("the header is '{}', expected 'metric,unit,value'", row.text));
  }
  std::map<std::string, std::pair<std::string, double>> by_name;
  while (reader.next(row)) {
    if (row.fields.size() != 3) {
      return damaged(file, row.line, fmt::format("'{}' is not 'metric,unit,value'", row.text));
    }
    const std::optional<double> value = csv_number(row.fields[2]);
    if (!value) {
      return damaged(file, row.line, fmt::format("the value '{}' is not a number", row.fields[2]));
    }
    if (!by_name.emplace(row.fields[0], std::pair{row.fields[1], *value}).second) {
      return damaged(file, row.line, fmt::format("metric '{}' appears twice", row.fields[0]));
    }
  }
  CaseResult result;
  if (const std::optional<std::string> warnings = read_text(folder / "warnings.txt")) {
    if (!complete(*warnings)) return damaged(folder / "warnings.txt", 0, kCutShort);
    std::istringstream warning_lines(*warnings);
    for (std::string warning; std::getline(warning_lines, warning);)
      result.warnings.push_back(warning);
  }
  for (const MetricSpec& metric : study.metrics) {
    auto found = by_name.find(metric.name);
    if (found == by_name.end()) return std::nullopt;  // written by another version of the study
    result.units.push_back(found->second.first);
    result.values.push_back(found->second.second);
  }
  result.ok = true;
  return result;
}

study_detail::StudyResults study_detail::collect_results(
    const Study& study, const std::vector<std::string>& directories,
    std::vector<std::string>* damaged) {
  const std::vector<StudyCase> cases = study.cases();
  // Mean over repeats, per (point, variant); NaN where a case is missing or failed.
  const int variants = static_cast<int>(study.variants.size());
  const std::size_t metrics = study.metrics.size();
  StudyResults results;
  results.variants = variants;
  std::vector<std::vector<double>> sums(study.points() * variants,
                                        std::vector<double>(metrics, 0.0));
  std::vector<int> counts(sums.size(), 0);
  results.units.assign(metrics, "");
  for (const StudyCase& study_case : cases) {
    throw_if_interrupted("while reading the case results");
    // The first usable result: a damaged one in one folder may be complete in another.
    std::optional<CaseResult> result;
    for (const std::string& directory : directories) {
      std::optional<CaseResult> found = read_case(study, study_case, directory);
      if (found && (!found->damaged || !result)) result = std::move(found);
      if (result && !result->damaged) break;
    }
    if (!result) {
      results.problems.push_back(fmt::format("{}: not run", study_case.name));
      continue;
    }
    if (result->damaged) {
      results.problems.push_back(
          fmt::format("{}: damaged result: {}", study_case.name, result->error));
      if (damaged != nullptr) damaged->push_back(result->error);
      continue;
    }
    if (!result->ok) {
      results.problems.push_back(fmt::format("{}: failed: {}", study_case.name, result->error));
      continue;
    }
    for (const std::string& warning : result->warnings) {
      results.warned.push_back(
          fmt::format("{}: {}", study_case.name, warning.substr(warning.find_first_not_of(' '))));
    }
    const int slot = study_case.point * variants + study_case.variant;
    for (std::size_t m = 0; m < metrics; ++m) {
      sums[slot][m] += result->values[m];
      results.units[m] = result->units[m];
    }
    ++counts[slot];
  }
  results.values.resize(sums.size());
  for (std::size_t slot = 0; slot < sums.size(); ++slot) {
    for (double sum : sums[slot])
      results.values[slot].push_back(counts[slot] > 0 ? sum / counts[slot] : std::nan(""));
  }
  return results;
}

std::string study_detail::notes_markdown(const StudyResults& results) {
  std::string markdown;
  if (!results.warned.empty()) {
    markdown +=
        "\n## Physical-range warnings\n\nThese cases ran to the end, but variables left their "
        "physical range (or components counted incidents); their numbers above are suspect.\n\n";
    for (const std::string& warning : results.warned) markdown += "- " + warning + "\n";
  }
  if (!results.problems.empty()) {
    markdown += "\n## Cases without results\n\n";
    for (const std::string& problem : results.problems) markdown += "- " + problem + "\n";
  }
  return markdown;
}

void study_detail::write_summary_files(const std::string& output_directory, const std::string& csv,
                                       const std::string& markdown) {
  create_output_folder(output_directory);
  // Both written out before either replaces an older one.
  OutputFile csv_file((std::filesystem::path(output_directory) / "summary.csv").string());
  OutputFile markdown_file((std::filesystem::path(output_directory) / "summary.md").string());
  csv_file.write(csv);
  markdown_file.write(markdown);
  csv_file.finish();
  markdown_file.finish();
  csv_file.commit();
  markdown_file.commit();
}

namespace {

// The comparison's summary texts: {csv, markdown}.
std::pair<std::string, std::string> comparison_summary(const Study& study,
                                                       const study_detail::StudyResults& results) {
  const int variants = static_cast<int>(study.variants.size());
  const std::size_t metrics = study.metrics.size();
  const std::vector<std::string>& units = results.units;
  auto value = [&](int point, int variant, std::size_t metric) {
    return results.value(point, variant, metric);
  };
  auto improvement = [&](int point, int variant, std::size_t metric) {
    const double base = value(point, study.baseline, metric);
    const double here = value(point, variant, metric);
    const double sign = study.metrics[metric].lower_is_better ? 1.0 : -1.0;
    return sign * (base - here) / std::fabs(base) * 100.0;
  };
  using study_detail::shown;
  auto shown_percent = [](double v) {
    return std::isfinite(v) ? fmt::format("{:.2f}", v) : std::string("n/a");
  };
  std::string csv = "metric,unit";
  std::string markdown = fmt::format("# Study {}\n\n", study.name);
  if (!study.repeats.first.empty()) {
    markdown +=
        fmt::format("Values are means over {} = {} ({} runs each).\n\n", study.repeats.first,
                    fmt::join(study.repeats.second, ", "), study.repeats.second.size());
  }
  markdown += fmt::format(
      "Improvement: (baseline - value) / |baseline| x 100 against `{}` "
      "(positive is better).\n",
      study.variants[study.baseline].name);
  for (int point = 0; point < study.points(); ++point) {
    const std::string suffix = study.sweep.empty() ? "" : "[" + study.point_label(point) + "]";
    for (const VariantSpec& variant : study.variants)
      csv += fmt::format(",{}{}", variant.name, suffix);
    for (int v = 0; v < variants; ++v) {
      if (v != study.baseline) {
        csv += fmt::format(",improvement_{}_vs_{}_pct{}", study.variants[v].name,
                           study.variants[study.baseline].name, suffix);
      }
    }
  }
  csv += "\n";
  for (std::size_t m = 0; m < metrics; ++m) {
    csv += fmt::format("{},{}", study.metrics[m].name, csv_field(units[m]));
    for (int point = 0; point < study.points(); ++point) {
      for (int v = 0; v < variants; ++v) csv += fmt::format(",{}", shown(value(point, v, m)));
      for (int v = 0; v < variants; ++v) {
        if (v != study.baseline) csv += fmt::format(",{}", shown_percent(improvement(point, v, m)));
      }
    }
    csv += "\n";
  }
  for (int point = 0; point < study.points(); ++point) {
    if (!study.sweep.empty()) markdown += fmt::format("\n## {}\n", study.point_label(point));
    markdown += "\n| metric | unit |";
    for (const VariantSpec& variant : study.variants)
      markdown += fmt::format(" {} |", variant.name);
    for (int v = 0; v < variants; ++v) {
      if (v != study.baseline)
        markdown += fmt::format(" {} vs {} [%] |", study.variants[v].name,
                                study.variants[study.baseline].name);
    }
    markdown += "\n|---|---|";
    for (int v = 0; v < 2 * variants - 1; ++v) markdown += "---:|";
    markdown += "\n";
    for (std::size_t m = 0; m < metrics; ++m) {
      markdown += fmt::format("| {} | {} |", study.metrics[m].name, units[m]);
      for (int v = 0; v < variants; ++v)
        markdown += fmt::format(" {} |", shown_to_read(value(point, v, m)));
      for (int v = 0; v < variants; ++v) {
        if (v != study.baseline)
          markdown += fmt::format(" {} |", shown_percent(improvement(point, v, m)));
      }
      markdown += "\n";
    }
  }
  markdown += study_detail::notes_markdown(results);
  return {csv, markdown};
}

}  // namespace

int write_summary(const Study& study, const std::vector<std::string>& directories,
                  const std::string& output_directory, std::vector<std::string>* damaged) {
  const study_detail::StudyResults results =
      study_detail::collect_results(study, directories, damaged);
  const auto [csv, markdown] = study.kind == StudyKind::kSensitivity
                                   ? study_detail::sensitivity_summary(study, results)
                                   : comparison_summary(study, results);
  study_detail::write_summary_files(output_directory, csv, markdown);
  return static_cast<int>(results.problems.size());
}

}  // namespace hpsim
