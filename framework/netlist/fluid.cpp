// The `fluid:` section: the hydraulic fluid's properties, each checked against its range.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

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

}  // namespace hpsim::netlist_detail
