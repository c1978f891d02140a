// The schematic of a model as a Graphviz graph (`hpsim graph`): a box per component,
// named by instance and type, with its ports as fields; a line per net, drawn by domain
// (hydraulic thick blue, translational green, rotational brown dashed, signal grey
// arrows from output to input); subsystems as nested clusters named by their instance.
// A net of two ports is one line between them, a net of more a junction dot.
#pragma once

#include <string>

#include "framework/core/model.hpp"

namespace hpsim {

// `depth` is how many subsystem levels are opened: below it a subsystem is one box
// standing for all its components (the nets inside it are not drawn, those that leave it
// end at the box). A negative depth opens every level. A non-empty `within`
// ("truck.corner1") draws only that subsystem's components and the nets between them;
// `depth` then counts from it. Throws ModelError when no component is inside it.
std::string schematic_dot(const Model& model, int depth = -1, const std::string& within = "");

}  // namespace hpsim
