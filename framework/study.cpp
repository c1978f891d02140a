#include "framework/study.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "framework/comfort.hpp"
#include "framework/damper_loop.hpp"
#include "framework/metrics.hpp"
#include "framework/netlist.hpp"
#include "framework/recorder.hpp"
#include "framework/system.hpp"
#include "framework/units.hpp"
#include "framework/yaml_text.hpp"
#include "solvers/simulator.hpp"

namespace hpsim {

namespace {

const std::set<std::string> kStatistics = {"rms",
                                           "mean",
                                           "min",
                                           "max",
                                           "peak_to_peak",
                                           "wk_rms",
                                           "wd_rms",
                                           "wk_vdv",
                                           "wd_vdv",
                                           "loop_energy",
                                           "loop_force_mode1",
                                           "loop_force_mode2",
                                           "loop_force_mode3",
                                           "loop_force_mode4",
                                           "loop_hysteresis_rebound",
                                           "loop_hysteresis_compression"};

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

// The scalar at `key` of map `entry`; a missing key is an error located at the entry.
std::string required(const std::string& file, const YAML::Node& entry, const std::string& key,
                     const std::string& what) {
  const YAML::Node node = entry[key];
  if (!node.IsDefined()) fail(file, entry, fmt::format("{} is missing ('{}:')", what, key));
  return scalar(file, node, what);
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

std::vector<std::pair<std::string, std::vector<std::string>>> read_lists(const std::string& file,
                                                                         const YAML::Node& node,
                                                                         const std::string& what) {
  std::vector<std::pair<std::string, std::vector<std::string>>> lists;
  if (!node) return lists;
  if (!node.IsMap())
    fail(file, node, fmt::format("'{}:' must be a map of parameter: [values]", what));
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->second.IsSequence() || it->second.size() == 0) {
      fail(file, it->second,
           fmt::format("'{}' values must be a non-empty list", it->first.Scalar()));
    }
    std::vector<std::string> values;
    // A copy: `it->second` lives in a temporary that a range-for would outlive.
    const YAML::Node list = it->second;
    for (const YAML::Node& value : list) values.push_back(scalar(file, value, "a value"));
    lists.emplace_back(it->first.Scalar(), values);
  }
  return lists;
}

// A folder-safe form of a parameter value: "20 ms" -> "20ms", "1/3" -> "1_3".
std::string slug(const std::string& text) {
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

double time_step(const std::vector<double>& times) {
  return times.size() > 1 ? (times.back() - times.front()) / static_cast<double>(times.size() - 1)
                          : 1.0;
}

int column_of(const Model& model, const std::string& name) {
  for (std::size_t i = 0; i < model.outputs.size(); ++i) {
    if (model.outputs[i].name == name) return static_cast<int>(i);
  }
  std::string known;
  for (const Output& output : model.outputs) known += (known.empty() ? "" : ", ") + output.name;
  throw std::runtime_error(
      fmt::format("the model records no output '{}' (outputs: {})", name, known));
}

bool is_weighted(const std::string& statistic) {
  return statistic == "wk_rms" || statistic == "wd_rms" || statistic == "wk_vdv" ||
         statistic == "wd_vdv";
}

Weighting weighting_of(const std::string& statistic) {
  return statistic[1] == 'k' ? Weighting::kWk : Weighting::kWd;
}

// What can be known to fail before the run: a window after its end, an output interval
// too coarse for a weighting.
void check_metrics_before_run(const Study& study, const Model& model) {
  check_metrics_window(study.metrics_from, model.settings.t_end, "metrics_from");
  for (const MetricSpec& metric : study.metrics) {
    if (!is_weighted(metric.statistic)) continue;
    try {
      check_weighting_interval(weighting_of(metric.statistic), model.settings.output_interval);
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(fmt::format("metric '{}': {}", metric.name, error.what()));
    }
  }
}

double compute(const MetricSpec& metric, const Model& model, const MemoryRecorder& recorder,
               double from) {
  std::vector<double> times, values;
  const int column = column_of(model, metric.output);
  for (std::size_t i = 0; i < recorder.times.size(); ++i) {
    if (recorder.times[i] < from - 1e-12) continue;
    times.push_back(recorder.times[i]);
    values.push_back(recorder.rows[i][column]);
  }
  if (values.empty()) throw std::runtime_error("no samples after metrics_from");
  const std::string& stat = metric.statistic;
  if (stat.rfind("loop_", 0) == 0) {
    const DamperLoopMetrics loop =
        analyze_damper_loop(recorder.times, recorder.column(column_of(model, "displacement")),
                            recorder.column(column_of(model, "velocity")), recorder.column(column),
                            metric.period, metric.velocity);
    const std::map<std::string, std::optional<double>> loop_values = {
        {"loop_energy", loop.energy_per_cycle},
        {"loop_force_mode1", loop.force_mode1},
        {"loop_force_mode2", loop.force_mode2},
        {"loop_force_mode3", loop.force_mode3},
        {"loop_force_mode4", loop.force_mode4},
        {"loop_hysteresis_rebound", loop.rebound_hysteresis},
        {"loop_hysteresis_compression", loop.compression_hysteresis}};
    const std::optional<double> value = loop_values.at(stat);
    if (!value)
      throw std::runtime_error(fmt::format("{}: the loop does not reach that branch", stat));
    return *value;
  }
  const double dt = time_step(times);
  if (is_weighted(stat)) {
    // With one sample there is no interval to weight at.
    if (values.size() < 2) {
      throw std::runtime_error(
          fmt::format("{} needs at least two samples after metrics_from", stat));
    }
    const std::vector<double> weighted = apply_weighting(weighting_of(stat), values, dt);
    if (stat.ends_with("vdv")) return vibration_dose_value(weighted, dt);
    double sum = 0.0;
    for (double v : weighted) sum += v * v;
    return std::sqrt(sum / static_cast<double>(weighted.size()));
  }
  double sum = 0.0, squares = 0.0, lowest = INFINITY, highest = -INFINITY;
  for (double v : values) {
    sum += v;
    squares += v * v;
    lowest = std::min(lowest, v);
    highest = std::max(highest, v);
  }
  const double n = static_cast<double>(values.size());
  if (stat == "rms") return std::sqrt(squares / n);
  if (stat == "mean") return sum / n;
  if (stat == "min") return lowest;
  if (stat == "max") return highest;
  return highest - lowest;
}

std::string metric_unit(const MetricSpec& metric, const Model& model) {
  if (metric.statistic.ends_with("vdv")) return "m/s^1.75";
  if (metric.statistic == "loop_energy") return "J";
  if (metric.statistic.rfind("loop_", 0) == 0) return "N";
  return model.outputs[column_of(model, metric.output)].unit;
}

std::string case_directory(const std::string& directory, const StudyCase& study_case) {
  return (std::filesystem::path(directory) / "cases" / study_case.name).string();
}

void write_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path);
  }
  std::filesystem::rename(temporary, path);
}

std::string format_value(double value) { return fmt::format("{:.10g}", value); }

}  // namespace

std::vector<StudyCase> Study::cases() const {
  std::vector<StudyCase> result;
  const int repeat_count = repeats.first.empty() ? 1 : static_cast<int>(repeats.second.size());
  for (std::size_t v = 0; v < variants.size(); ++v) {
    for (int point = 0; point < points(); ++point) {
      for (int repeat = 0; repeat < repeat_count; ++repeat) {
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
          study_case.name += "__" + slug(repeats.first) + "_" + slug(repeats.second[repeat]);
        }
        result.push_back(std::move(study_case));
      }
    }
  }
  return result;
}

int Study::points() const {
  int count = 1;
  for (const auto& [name, values] : sweep) count *= static_cast<int>(values.size());
  return count;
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
Study study_from_yaml(const YAML::Node& root, const std::string& path) {
  if (!root.IsMap()) fail(path, root, "a study must be a YAML map with 'variants:' and 'metrics:'");
  static const std::set<std::string> kKeys = {"study", "description", "variants", "baseline",
                                              "sweep", "repeats",     "metrics",  "settings"};
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (kKeys.count(it->first.Scalar()) == 0) {
      fail(path, it->first,
           fmt::format("unknown key '{}' (expected one of: study, description, "
                       "variants, baseline, sweep, repeats, metrics, settings)",
                       it->first.Scalar()));
    }
  }
  Study study;
  study.file = path;
  study.name = root["study"] ? root["study"].Scalar() : std::filesystem::path(path).stem().string();
  const YAML::Node variants = root["variants"];
  if (!variants || !variants.IsSequence() || variants.size() == 0) {
    fail(path, variants ? variants : root, "'variants:' must be a list of {name, model, set}");
  }
  std::set<std::string> names;
  for (const YAML::Node& entry : variants) {
    if (!entry.IsMap()) fail(path, entry, "a variant must be a map {name: ..., model: ...}");
    VariantSpec variant{required(path, entry, "name", "a variant's 'name'"),
                        required(path, entry, "model", "a variant's 'model'"),
                        read_overrides(path, entry["set"])};
    if (!names.insert(variant.name).second) {
      fail(path, entry["name"], fmt::format("duplicate variant name '{}'", variant.name));
    }
    std::error_code missing;  // a name too long for the file system is an error, not a throw
    if (!std::filesystem::is_regular_file(study.model_path(variant), missing)) {
      fail(path, entry["model"],
           fmt::format("model file '{}' does not exist", study.model_path(variant)));
    }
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
  study.sweep = read_lists(path, root["sweep"], "sweep");
  const auto repeats = read_lists(path, root["repeats"], "repeats");
  if (repeats.size() > 1) fail(path, root["repeats"], "'repeats:' takes one parameter (e.g. seed)");
  if (!repeats.empty()) study.repeats = repeats.front();
  const YAML::Node metrics = root["metrics"];
  if (!metrics || !metrics.IsSequence() || metrics.size() == 0) {
    fail(path, metrics ? metrics : root, "'metrics:' must be a list of {output, statistic}");
  }
  std::set<std::string> metric_names;
  for (const YAML::Node& entry : metrics) {
    if (!entry.IsMap()) fail(path, entry, "a metric must be a map {output: ..., statistic: ...}");
    MetricSpec metric;
    metric.output = required(path, entry, "output", "a metric's 'output'");
    metric.statistic =
        entry["statistic"] ? required(path, entry, "statistic", "'statistic'") : "rms";
    if (kStatistics.count(metric.statistic) == 0) {
      std::string known;
      for (const auto& s : kStatistics) known += (known.empty() ? "" : ", ") + s;
      fail(path, entry["statistic"],
           fmt::format("unknown statistic '{}' (known: {})", metric.statistic, known));
    }
    metric.name = entry["name"] ? required(path, entry, "name", "'name'")
                                : metric.output + "_" + metric.statistic;
    if (!metric_names.insert(metric.name).second) {
      fail(path, entry, fmt::format("duplicate metric name '{}'", metric.name));
    }
    try {
      if (entry["period"]) metric.period = parse_value_as(entry["period"].Scalar(), "s");
      if (entry["velocity"]) metric.velocity = parse_value_as(entry["velocity"].Scalar(), "m/s");
    } catch (const UnitError& error) {
      fail(path, entry, fmt::format("metric '{}': {}", metric.name, error.what()));
    }
    if (metric.statistic.rfind("loop_", 0) == 0 && !(metric.period > 0)) {
      fail(path, entry, fmt::format("metric '{}': loop statistics need a 'period'", metric.name));
    }
    if (entry["better"]) {
      const std::string better = required(path, entry, "better", "'better'");
      if (better != "lower" && better != "higher")
        fail(path, entry["better"], "'better' is lower or higher");
      metric.lower_is_better = better == "lower";
    }
    study.metrics.push_back(metric);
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
  return study;
}
}  // namespace

CaseResult run_case(const Study& study, const StudyCase& study_case, const std::string& directory) {
  const std::string folder = case_directory(directory, study_case);
  std::filesystem::create_directories(folder);
  std::filesystem::remove(std::filesystem::path(folder) / "error.txt");
  CaseResult result;
  try {
    LoadOptions options;
    options.overrides = study_case.overrides;
    options.t_end = study.t_end;
    if (study.max_wall > 0.0) options.max_wall = study.max_wall;
    const Model model = load_model(study.model_path(study.variants[study_case.variant]), options);
    check_metrics_before_run(study, model);
    System system(model);
    CsvRecorder csv((std::filesystem::path(folder) / "result.csv").string(), model.outputs);
    struct Both final : OutputSink {
      OutputSink* first;
      MemoryRecorder* second;
      void record(double t, std::span<const double> values) override {
        first->record(t, values);
        second->record(t, values);
      }
    };
    MemoryRecorder memory;
    Both both;
    both.first = &csv;
    both.second = &memory;
    simulate(system, model.settings, both);
    csv.commit();
    std::string text = "metric,unit,value\n";
    for (const MetricSpec& metric : study.metrics) {
      const double value = compute(metric, model, memory, study.metrics_from);
      result.values.push_back(value);
      result.units.push_back(metric_unit(metric, model));
      text += fmt::format("{},{},{}\n", metric.name, result.units.back(), format_value(value));
    }
    write_atomically((std::filesystem::path(folder) / "metrics.csv").string(), text);
    result.ok = true;
  } catch (const InterruptedError&) {
    throw;  // not the case's failure: the batch stops
  } catch (const std::exception& error) {
    result.ok = false;
    result.error = error.what();
    std::filesystem::remove(std::filesystem::path(folder) / "metrics.csv");
    write_atomically((std::filesystem::path(folder) / "error.txt").string(), result.error + "\n");
  }
  return result;
}

std::optional<CaseResult> read_case(const Study& study, const StudyCase& study_case,
                                    const std::string& directory) {
  const std::filesystem::path folder = case_directory(directory, study_case);
  CaseResult result;
  if (std::ifstream error(folder / "error.txt"); error) {
    std::getline(error, result.error);
    return result;
  }
  std::ifstream metrics(folder / "metrics.csv");
  if (!metrics) return std::nullopt;
  std::string line;
  std::getline(metrics, line);
  std::map<std::string, std::pair<std::string, double>> by_name;
  while (std::getline(metrics, line)) {
    std::stringstream fields(line);
    std::string name, unit, value;
    std::getline(fields, name, ',');
    std::getline(fields, unit, ',');
    std::getline(fields, value, ',');
    by_name[name] = {unit, std::stod(value)};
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

int write_summary(const Study& study, const std::vector<std::string>& directories,
                  const std::string& output_directory) {
  const std::vector<StudyCase> cases = study.cases();
  // Mean over repeats, per (point, variant); NaN where a case is missing or failed.
  const int variants = static_cast<int>(study.variants.size());
  const std::size_t metrics = study.metrics.size();
  std::vector<std::vector<double>> sums(study.points() * variants,
                                        std::vector<double>(metrics, 0.0));
  std::vector<int> counts(sums.size(), 0);
  std::vector<std::string> units(metrics, "");
  std::vector<std::string> problems;
  for (const StudyCase& study_case : cases) {
    std::optional<CaseResult> result;
    for (const std::string& directory : directories) {
      if ((result = read_case(study, study_case, directory))) break;
    }
    if (!result) {
      problems.push_back(fmt::format("{}: not run", study_case.name));
      continue;
    }
    if (!result->ok) {
      problems.push_back(fmt::format("{}: failed: {}", study_case.name, result->error));
      continue;
    }
    const int slot = study_case.point * variants + study_case.variant;
    for (std::size_t m = 0; m < metrics; ++m) {
      sums[slot][m] += result->values[m];
      units[m] = result->units[m];
    }
    ++counts[slot];
  }
  auto value = [&](int point, int variant, std::size_t metric) {
    const int slot = point * variants + variant;
    return counts[slot] > 0 ? sums[slot][metric] / counts[slot] : std::nan("");
  };
  auto improvement = [&](int point, int variant, std::size_t metric) {
    const double base = value(point, study.baseline, metric);
    const double here = value(point, variant, metric);
    const double sign = study.metrics[metric].lower_is_better ? 1.0 : -1.0;
    return sign * (base - here) / std::fabs(base) * 100.0;
  };
  auto shown = [](double v) { return std::isnan(v) ? std::string("n/a") : format_value(v); };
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
  std::vector<std::string> columns;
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
    csv += fmt::format("{},{}", study.metrics[m].name, units[m]);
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
        markdown += fmt::format(" {} |", shown(value(point, v, m)));
      for (int v = 0; v < variants; ++v) {
        if (v != study.baseline)
          markdown += fmt::format(" {} |", shown_percent(improvement(point, v, m)));
      }
      markdown += "\n";
    }
  }
  if (!problems.empty()) {
    markdown += "\n## Cases without results\n\n";
    for (const std::string& problem : problems) markdown += "- " + problem + "\n";
  }
  std::filesystem::create_directories(output_directory);
  write_atomically((std::filesystem::path(output_directory) / "summary.csv").string(), csv);
  write_atomically((std::filesystem::path(output_directory) / "summary.md").string(), markdown);
  return static_cast<int>(problems.size());
}

}  // namespace hpsim
