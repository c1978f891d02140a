// Reads a CSV written by hpsim (header row of names, then numeric rows).
#pragma once

#include <string>
#include <vector>

namespace hpsim {

struct CsvTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  // The column called `name`; throws std::runtime_error listing the names otherwise.
  const std::vector<double>& column(const std::string& name) const;
};

// Throws std::runtime_error naming the file and line of any malformed row.
CsvTable read_csv(const std::string& path);

}  // namespace hpsim
