// Loads a YAML netlist into a Model. See docs/netlist-format.md.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "framework/model.hpp"

namespace hpsim {

struct LoadOptions {
  // `--set name=value`: a model parameter ("ms") or a component parameter
  // ("body.mass"); the value is netlist text ("2000 kg").
  std::vector<std::pair<std::string, std::string>> overrides;
  std::optional<double> t_end;     // overrides simulation.t_end
  std::optional<double> max_wall;  // overrides simulation.max_wall [s]
  bool strict = false;             // --strict: on_violation is error whatever the netlist says
};

// Throws ModelError naming file:line:column for every error in the netlist.
Model load_model(const std::string& path, const LoadOptions& options = {});
// Same, from text; `path` names it in messages.
Model load_model_from_string(const std::string& text, const std::string& path,
                             const LoadOptions& options = {});

}  // namespace hpsim
