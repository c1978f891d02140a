// A file of `--set` overrides (`run --set-file`, `batch --set-file`): a YAML map of
// parameter: value, as `hpsim optimize` writes its best.yaml.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace hpsim {

// The overrides in file order. Throws ModelError (file:line:column) for a file that is not
// such a map: a value that is a list or a map, a key given twice.
std::vector<std::pair<std::string, std::string>> read_set_file(const std::string& path);

}  // namespace hpsim
