// Test netlists around the truck subsystem of models/truck/.
#pragma once

#include <fmt/format.h>

#include <string>

#include "framework/netlist/netlist.hpp"

namespace hpsim::testing {

// The truck (models/truck/truck.yaml, parameters.yaml included) as component `truck`,
// with `instance_parameters` (", name: value, ...") on the instance and `rest` (outputs,
// simulation settings) after it.
inline std::string truck_netlist(const std::string& instance_parameters, const std::string& rest) {
  const std::string truck_dir = std::string(HPSIM_SOURCE_DIR) + "/models/truck/";
  return "include_parameters: " + truck_dir +
         "parameters.yaml\ncomponents:\n  truck: {subsystem: " + truck_dir + "truck.yaml" +
         instance_parameters + "}\n" + rest;
}

// Overrides `parameter` (a path below a corner, "damper.damping") on all eight corners.
inline void set_on_every_corner(LoadOptions& options, const std::string& parameter,
                                const std::string& value) {
  for (int k = 1; k <= 8; ++k) {
    options.overrides.emplace_back(fmt::format("truck.corner{}.{}", k, parameter), value);
  }
}

}  // namespace hpsim::testing
