#pragma once
// The one rule for names that come from other people's files and end up somewhere that reads
// them as more than text (README, "Names"):
// - a name that becomes a file or folder name (a scenario's `name`: its output folder) is 1–100
//   characters of A–Z a–z 0–9 . _ + -, starting with a letter or digit, and not one of the names
//   ecpd writes beside the scenario folders;
// - a joint or link name (a CSV column header q_<joint>, plot and report text) is 1–200 bytes of
//   UTF-8 without control characters, commas or double quotes.
// Anything else is refused before anything is run or written (InputError, exit 2). Text that
// goes into HTML or gnuplot is escaped or quoted there as well (reports/html.h, plots.cpp).
#include <optional>
#include <string>

namespace ecpd {

// Why `name` cannot be a file name, or nothing when it can.
std::optional<std::string> fileNameProblem(const std::string& name);
// Why `name` cannot be a joint or link name, or nothing when it can.
std::optional<std::string> modelNameProblem(const std::string& name);

}  // namespace ecpd
