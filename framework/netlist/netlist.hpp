// Loads a YAML netlist into a Model. See docs/netlist-format.md.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/model.hpp"
#include "framework/core/units.hpp"

namespace hpsim {

struct LoadOptions {
  // `--set name=value`: a model parameter ("ms") or a component parameter
  // ("body.mass"); the value is netlist text ("2000 kg").
  std::vector<std::pair<std::string, std::string>> overrides;
  std::optional<double> t_end;            // overrides simulation.t_end
  std::optional<double> output_interval;  // overrides simulation.output_interval [s], > 0
  std::optional<double> max_wall;         // overrides simulation.max_wall [s]
  bool strict = false;  // --strict: on_violation is error whatever the netlist says
};

// Throws ModelError naming file:line:column for every error in the netlist.
Model load_model(const std::string& path, const LoadOptions& options = {});
// Same, from text; `path` names it in messages.
Model load_model_from_string(const std::string& text, const std::string& path,
                             const LoadOptions& options = {});

// What `--set NAME=...` replaces in a model: a model parameter ("ms"), a component's
// parameter ("body.mass"; its default when the netlist gives none) or a subsystem
// instance's ("damper.piston_diameter").
struct ParameterLookup {
  bool found = false;             // false: the model has no parameter of that name
  std::optional<Quantity> value;  // in SI; empty for a word, a boolean, text or a list
  std::string text;               // as written: "6000 N*s/m", "$k_s", "C"
  std::string unit;               // a component parameter's declared unit ("N/m"), else ""
};

// load_model, looking each of `names` up in the model as it loads (with the overrides of
// `options`): `lookups` gets one entry per name, in order.
Model load_model_with_lookups(const std::string& path, const LoadOptions& options,
                              const std::vector<std::string>& names,
                              std::vector<ParameterLookup>& lookups);

}  // namespace hpsim
