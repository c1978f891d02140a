// Reads and quotes CSV as hpsim writes it: rows of comma-separated fields, a field that
// holds a comma, a quote or a line break quoted ("a,b", "say ""hi""", a line break kept
// inside the quotes). A carriage return outside quotes is dropped, so CRLF files read too.
#pragma once

#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace hpsim {

struct CsvRow {
  int line = 0;                     // where the row starts, counted from 1
  std::string text;                 // the row as written, without its line break
  std::vector<std::string> fields;  // unquoted; a blank line is one empty field
};

// The rows of a CSV one at a time, so that a file is never held whole.
class CsvReader {
 public:
  explicit CsvReader(std::istream& in) : in_(in) {}
  // The next row into `row`; false at the end of the input.
  bool next(CsvRow& row);

 private:
  std::istream& in_;
  int line_ = 0;
};

// `text` as a CSV field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);
// The number a whole field spells ("0.5", "-1e-3", "nan", "inf"); std::nullopt otherwise,
// for a blank or a trailing character too.
std::optional<double> csv_number(const std::string& field);

// A numeric CSV: a header row of names, then rows of numbers; blank lines are skipped.
struct CsvTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  // The column called `name`; throws std::runtime_error listing the names otherwise.
  const std::vector<double>& column(const std::string& name) const;
};

// Throws std::runtime_error naming the file and line of any malformed row.
CsvTable read_csv(const std::string& path);

}  // namespace hpsim
