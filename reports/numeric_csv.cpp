#include "reports/numeric_csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "common/input_file.h"

namespace ecpd::reports {
namespace {

// The fields of one line, split at commas (no quoting: ecpd's CSVs hold numbers and names).
std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    out.push_back(
        line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from));
    if (comma == std::string_view::npos) return out;
    from = comma + 1;
  }
}

bool parseNumber(std::string_view field, double& value) {
  if (field.empty()) return false;
  const char* begin = field.data();
  const char* end = begin + field.size();
  if (*begin == '+') ++begin;  // from_chars takes no leading '+'
  const auto [at, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && at == end;
}

std::string shown(std::string_view field) {  // a field, shortened for a one-line message
  std::string s(field.substr(0, 40));
  return field.size() > 40 ? s + "..." : s;
}

}  // namespace

const std::vector<double>& NumericCsv::column(const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return columns[k];
  throw InputError(fmt::format("{}: no column '{}' in the header (expected it there)", path, name));
}

NumericCsv parseNumericCsv(const std::string& text, const std::string& path) {
  NumericCsv csv;
  csv.path = path;
  std::string_view rest(text);
  std::size_t line_number = 0;
  auto nextLine = [&](std::string_view& line) {
    if (rest.empty()) return false;
    const std::size_t nl = rest.find('\n');
    line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    return true;
  };
  std::string_view line;
  if (!nextLine(line) || line.empty())
    throw InputError(
        fmt::format("{}: line 1: no header row (expected comma-separated column names)", path));
  for (std::string_view name : split(line)) {
    if (name.empty())
      throw InputError(fmt::format(
          "{}: line 1: an empty column name in the header (expected comma-separated names)", path));
    csv.names.emplace_back(name);
  }
  csv.columns.resize(csv.names.size());
  const auto rows = static_cast<std::size_t>(std::count(rest.begin(), rest.end(), '\n')) + 1;
  for (auto& column : csv.columns) column.reserve(rows);
  const std::size_t width = csv.names.size();
  auto wrongCount = [&](std::size_t fields) {
    return InputError(fmt::format("{}: line {}: {} fields, expected {} (one per header column)",
                                  path, line_number, fields, width));
  };
  while (nextLine(line)) {
    if (line.empty() && rest.empty()) break;  // the newline ending the last row
    // The fields in place, left to right; a row with too few or too many is named whole.
    std::size_t k = 0, from = 0;
    for (;; ++k) {
      const std::size_t comma = line.find(',', from);
      const std::string_view field = line.substr(
          from, comma == std::string_view::npos ? std::string_view::npos : comma - from);
      if (k < width) {
        double value = 0.0;
        if (!parseNumber(field, value)) {
          if (const std::size_t fields = split(line).size(); fields != width)
            throw wrongCount(fields);  // the count is what is wrong first
          throw InputError(fmt::format("{}: line {}: column '{}' is '{}', expected a number", path,
                                       line_number, csv.names[k], shown(field)));
        }
        csv.columns[k].push_back(value);
      }
      if (comma == std::string_view::npos) break;
      from = comma + 1;
    }
    if (k + 1 != width) throw wrongCount(k + 1);
  }
  return csv;
}

NumericCsv readNumericCsv(const std::string& path) {
  return parseNumericCsv(readInputFile(path, "file", kMaxCsvBytes), path);
}

}  // namespace ecpd::reports
