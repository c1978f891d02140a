// The model library: where `subsystem:` files are found, and what one offers. A relative
// subsystem path is looked for, in order, in the folder of the netlist that names it, in
// each folder of the HPSIM_PATH environment variable (':'-separated), and in the installed
// library (<prefix>/share/hpsim/models, or the source tree's models/ for a build that is
// not installed): `subsystem: dampers/proposed_hpd.yaml` works from anywhere.
#pragma once

#include <string>
#include <vector>

namespace hpsim {

// The library folders after the netlist's own: HPSIM_PATH's, then the installed one.
std::vector<std::string> model_library_folders();

// The first existing file `relative` names along the search path from `netlist_file`;
// empty when none exists (`searched` then holds the places looked in).
std::string find_model_file(const std::string& relative, const std::string& netlist_file,
                            std::vector<std::string>* searched = nullptr);

// Every subsystem file (a YAML file with a top-level `subsystem:` key) in the library
// folders, as the relative path a netlist names it by, sorted.
std::vector<std::string> library_subsystems();

// `hpsim describe FILE.yaml`: a subsystem file's ports, parameters (with their values as
// written and their comments) and outputs. Throws ModelError for a file that is not one.
std::string describe_subsystem_file(const std::string& path);

}  // namespace hpsim
