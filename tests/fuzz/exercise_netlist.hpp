// What the netlist fuzz target does with one input, shared with the regression test that
// replays its findings: load the text as a netlist in models/quarter_car/ (so its relative
// subsystem paths resolve), assemble it, and evaluate one residual and one Jacobian.
#pragma once

#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/netlist/netlist.hpp"

namespace hpsim::fuzz {

inline void exercise_netlist(const std::string& text) {
  const Model model =
      load_model_from_string(text, std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/fuzz.yaml");
  System system(model);
  std::vector<double> residual(static_cast<std::size_t>(system.size()));
  std::vector<double> values;
  system.residual(model.settings.t_start, system.start_y().data(), system.start_yp().data(),
                  residual.data());
  system.jacobian(model.settings.t_start, system.start_y().data(), system.start_yp().data(), 1.0,
                  values);
}

}  // namespace hpsim::fuzz
