// The `simulation:` section and the command-line options that override it.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

double Loader::real_setting(const YAML::Node& node, const std::string& key,
                            const std::string& unit) {
  const YAML::Node value = node[key];
  if (!value.IsScalar()) fail(value, fmt::format("simulation '{}' must be a value", key));
  return value_in_unit(value_source(value), fmt::format("simulation '{}'", key), unit);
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

}  // namespace hpsim::netlist_detail
