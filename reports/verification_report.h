#pragma once
// report.html of a verification, built only from its files: DIR/verification.json and, for
// each scenario listed there, DIR/<scenario>/{trace.csv, budget.csv, summary.json}.
// `ecpd verify` writes those files and then calls writeReportFromDirectory; `ecpd report DIR`
// calls it alone. One code path, so both give the same bytes.
#include <nlohmann/json.hpp>
#include <string>

namespace ecpd::reports {

// The page: the verdict table, the computed findings and the thesis's claims (each section
// only when its array is non-empty), the provenance, then `panels` (HTML, inserted as is).
// `source` names the JSON in messages. Throws InputError naming `source` and the field when
// `verification` lacks one or has the wrong type.
std::string verdictHtml(const nlohmann::json& verification, const std::string& panels,
                        const std::string& source = "verification.json");

// The text of report.html for DIR: every file is read and checked before any panel is drawn;
// the panels (gnuplot) are drawn on `threads` threads (0 = one per core), the result the same
// whatever the number. Throws InputError naming the file (and the line or field) and what was
// expected.
std::string reportFromDirectory(const std::string& dir, unsigned threads = 0);

// Checks DIR is an existing, writable folder, builds the report and writes DIR/report.html
// atomically; on any error report.html is left as it was.
void writeReportFromDirectory(const std::string& dir, unsigned threads = 0);

}  // namespace ecpd::reports
