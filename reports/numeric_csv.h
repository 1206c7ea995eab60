#pragma once
// A reader for the all-numeric CSV files ecpd writes (trace.csv, budget.csv): one header row
// of column names, then rows of numbers (inf and nan allowed, as %g prints them). Columns are
// looked up by their header name.
#include <string>
#include <vector>

namespace ecpd::reports {

struct NumericCsv {
  std::string path;
  std::vector<std::string> names;            // the header, in order
  std::vector<std::vector<double>> columns;  // columns[k][row], in header order

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  // The column named `name`. Throws InputError naming the file and the missing column.
  const std::vector<double>& column(const std::string& name) const;
};

// Reads `path`. Throws InputError naming the file, and the line for a malformed row (wrong
// number of fields, an empty field, a field that is not a number).
NumericCsv readNumericCsv(const std::string& path);
// The same from text already read; `path` names it in messages.
NumericCsv parseNumericCsv(const std::string& text, const std::string& path);

}  // namespace ecpd::reports
