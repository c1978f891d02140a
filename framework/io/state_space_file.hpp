// The file of a state-space model (framework/numerics/state_space.hpp). It is YAML:
//
//   kind: discrete            # or continuous
//   sample_time: 0.01         # [s], discrete only
//   states: [x1, x2]          # names (optional)
//   inputs: [u]
//   outputs: [y]
//   input_units: [m]          # optional: what u and y are in
//   output_units: [mm]
//   A: [[0.9, 0.1], [0, 0.8]] # rows
//   B: [[0], [1]]
//   C: [[1, 0]]
//   D: [[0]]
//   K: [[0.1], [0.2]]         # optional
//   fit_percent: 94.5         # optional: how well an identified model fits its data
#pragma once

#include <string>

#include "framework/numerics/state_space.hpp"

namespace hpsim {

// Written whole or not at all (framework/io/output_file.hpp).
void write_state_space(const StateSpaceModel& model, const std::string& path);
// Throws ModelError located at the offending key (file:line:column).
StateSpaceModel read_state_space(const std::string& path);

}  // namespace hpsim
