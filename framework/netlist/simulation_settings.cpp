// The `simulation:` section and the command-line options that override it.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "framework/core/suggest.hpp"
#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

double Loader::real_setting(const YAML::Node& node, const std::string& key,
                            const std::string& unit) {
  const YAML::Node value = node[key];
  if (!value.IsScalar()) fail(value, fmt::format("simulation '{}' must be a value", key));
  return value_in_unit(value_source(value), fmt::format("simulation '{}'", key), unit);
}

// A setting of `simulation:` as the parsers of kSimulationSettings read it: its value, read
// and reported through the loader.
class SimulationSettingValue {
 public:
  SimulationSettingValue(Loader& loader, const YAML::Node& section, std::string key,
                         const YAML::Node& value)
      : loader_(loader), section_(section), key_(std::move(key)), value_(value) {}

  const std::string& key() const { return key_; }
  // In SI, checked to have the dimension of `unit`.
  double real(const std::string& unit) const { return loader_.real_setting(section_, key_, unit); }
  // The same, refused unless it is > 0.
  double positive(const std::string& unit) const {
    const double value = real(unit);
    if (!(value > 0)) fail(fmt::format("{} must be > 0", key_));
    return value;
  }
  // A whole number, at least `lowest`.
  long long integer(long long lowest) const {
    return loader_.integer_setting(section_, key_, lowest);
  }
  bool is_scalar() const { return value_.IsScalar(); }
  // The text of a word setting: "klu", "error".
  std::string word() const { return value_.Scalar(); }
  [[noreturn]] void fail(const std::string& message) const { loader_.fail(value_, message); }

 private:
  Loader& loader_;
  const YAML::Node& section_;  // the `simulation:` map
  std::string key_;
  YAML::Node value_;
};

namespace {

// Reads one setting's value into `settings`, or fails at it.
using SimulationSettingParser = void (*)(const SimulationSettingValue& value,
                                         SimulationSettings& settings);

struct SimulationSetting {
  std::string_view key;
  SimulationSettingParser parse;
};

// rtol and atol: a fraction, in (0, 1).
double tolerance(const SimulationSettingValue& value) {
  const double tolerance = value.real("1");
  if (!(tolerance > 0 && tolerance < 1))
    value.fail(fmt::format("{} must be in (0, 1)", value.key()));
  return tolerance;
}

// Every key of `simulation:`, in the order the message about an unknown key lists them.
const SimulationSetting kSimulationSettings[] = {
    {"t_start", [](const SimulationSettingValue& value,
                   SimulationSettings& settings) { settings.t_start = value.real("s"); }},
    {"t_end", [](const SimulationSettingValue& value,
                 SimulationSettings& settings) { settings.t_end = value.real("s"); }},
    {"output_interval",
     [](const SimulationSettingValue& value, SimulationSettings& settings) {
       settings.output_interval = value.positive("s");
     }},
    {"rtol", [](const SimulationSettingValue& value,
                SimulationSettings& settings) { settings.rtol = tolerance(value); }},
    {"atol", [](const SimulationSettingValue& value,
                SimulationSettings& settings) { settings.atol = tolerance(value); }},
    {"max_step", [](const SimulationSettingValue& value,
                    SimulationSettings& settings) { settings.max_step = value.positive("s"); }},
    {"initial_step",
     [](const SimulationSettingValue& value, SimulationSettings& settings) {
       settings.initial_step = value.positive("s");
     }},
    {"max_wall", [](const SimulationSettingValue& value,
                    SimulationSettings& settings) { settings.max_wall = value.positive("s"); }},
    {"max_steps", [](const SimulationSettingValue& value,
                     SimulationSettings& settings) { settings.max_steps = value.integer(1); }},
    {"max_rows",
     [](const SimulationSettingValue& value, SimulationSettings& settings) {
       settings.max_rows = static_cast<double>(value.integer(1));
     }},
    {"on_violation",
     [](const SimulationSettingValue& value, SimulationSettings& settings) {
       const std::string policy = value.is_scalar() ? value.word() : "";
       if (policy != "warn" && policy != "error") {
         value.fail(
             fmt::format("on_violation must be 'warn' (report each variable that leaves its "
                         "physical range, and go on) or 'error' (stop the run there){}",
                         policy.empty() ? "" : fmt::format(", not '{}'", shown(policy))));
       }
       settings.on_violation = policy == "error" ? ViolationPolicy::kError : ViolationPolicy::kWarn;
     }},
    {"linear_solver",
     [](const SimulationSettingValue& value, SimulationSettings& settings) {
       settings.linear_solver = value.word();
       if (settings.linear_solver != "auto" && settings.linear_solver != "klu" &&
           settings.linear_solver != "dense") {
         value.fail("linear_solver must be auto, klu or dense");
       }
     }},
    {"klu_ordering",
     [](const SimulationSettingValue& value, SimulationSettings& settings) {
       static const std::vector<std::string> kOrderings = {"amd", "colamd", "natural"};
       const auto found = std::find(kOrderings.begin(), kOrderings.end(), value.word());
       if (found == kOrderings.end()) value.fail("klu_ordering must be amd, colamd or natural");
       settings.klu_ordering = static_cast<int>(found - kOrderings.begin());
     }},
    {"start",
     [](const SimulationSettingValue& value, SimulationSettings& settings) {
       const std::string start = value.word();
       if (start != "given" && start != "equilibrium" && start != "settle") {
         value.fail(
             "start must be 'given' (start values as declared), 'equilibrium' "
             "(solve the deflections for static equilibrium first) or 'settle' "
             "(a damped run at frozen time first)");
       }
       settings.start_at_equilibrium = start == "equilibrium";
       settings.start_settled = start == "settle";
     }},
    {"settle_time",
     [](const SimulationSettingValue& value, SimulationSettings& settings) {
       settings.settle_time = value.positive("s");
     }},
    {"settle_damping",
     [](const SimulationSettingValue& value, SimulationSettings& settings) {
       settings.settle_damping = value.positive("N*s/m");
     }},
};

const SimulationSetting* find_simulation_setting(std::string_view key) {
  for (const SimulationSetting& setting : kSimulationSettings) {
    if (setting.key == key) return &setting;
  }
  return nullptr;
}

// "t_start, t_end, ...": the keys the message about an unknown one names.
std::string simulation_setting_names() {
  std::vector<std::string> names;
  for (const SimulationSetting& setting : kSimulationSettings) names.emplace_back(setting.key);
  return join(names);
}

}  // namespace

void Loader::load_simulation(const YAML::Node& node, Model& model) {
  SimulationSettings& settings = model.settings;
  if (node) {
    if (!node.IsMap()) fail(node, "'simulation:' must be a map, e.g. {t_end: 2 s}");
    check_map_keys(node, "simulation");
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      const SimulationSetting* setting = find_simulation_setting(key);
      if (setting == nullptr) {
        std::vector<std::string> keys;
        for (const SimulationSetting& known : kSimulationSettings) keys.emplace_back(known.key);
        fail(it->first, fmt::format("unknown simulation setting '{}'{} (known: {})", key,
                                    did_you_mean(key, keys), simulation_setting_names()));
      }
      setting->parse(SimulationSettingValue(*this, node, key, it->second), settings);
    }
  }
  if (options_.t_end) settings.t_end = *options_.t_end;
  if (options_.output_interval) settings.output_interval = *options_.output_interval;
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

}  // namespace hpsim::netlist_detail
