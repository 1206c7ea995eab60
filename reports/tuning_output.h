#pragma once
// What `ecpd tune` writes (CONTRACT.md): tuned.yaml (a scenario's controller block with the
// tuned parameters, ready to paste or to --set), tuning.json (Ipopt's status and history, every
// evaluation, before/after), report.html (before/after panels, energy margins, convergence),
// verification/ (the re-verification campaign, as `ecpd verify` writes it) and before/<scenario>/
// (each scenario's run with the start point's parameters).
#include <nlohmann/json.hpp>
#include <string>

#include "tuning/tune_run.h"

namespace ecpd::reports {

std::string tunedYaml(const tuning::TuningSpec& spec, const tuning::TuneOutcome& outcome);
nlohmann::json tuningJson(const tuning::TuningSpec& spec, const tuning::TuneOutcome& outcome);
void writeTuning(const std::string& dir, const tuning::TuningSpec& spec,
                 const tuning::TuneOutcome& outcome);

// report.html of a tuning, built only from its files (DIR/tuning.json, DIR/verification/
// verification.json, DIR/before/<scenario>/trace.csv, DIR/verification/<scenario>/trace.csv):
// `ecpd tune` writes those and calls this; `ecpd report DIR` calls it alone. Throws InputError
// naming the file and the field, column or line; report.html is then left as it was.
std::string tuningReportFromDirectory(const std::string& dir);
void writeTuningReportFromDirectory(const std::string& dir);

}  // namespace ecpd::reports
