#pragma once
// What `ecpd tune` writes (CONTRACT.md): tuned.yaml (a scenario's controller block with the
// tuned parameters, ready to paste or to --set), tuning.json (Ipopt's status and history, every
// evaluation, before/after), report.html (before/after panels, energy margins, convergence),
// and verification/ (the re-verification campaign, as `ecpd verify` writes it).
#include <nlohmann/json.hpp>
#include <string>

#include "tuning/tune_run.h"

namespace ecpd::reports {

std::string tunedYaml(const tuning::TuningSpec& spec, const tuning::TuneOutcome& outcome);
nlohmann::json tuningJson(const tuning::TuningSpec& spec, const tuning::TuneOutcome& outcome);
void writeTuning(const std::string& dir, const tuning::TuningSpec& spec, const tuning::TuneOutcome& outcome);

}  // namespace ecpd::reports
