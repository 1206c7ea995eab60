#pragma once
// verification.json, one folder per scenario (trace.csv, budget.csv, summary.json) and the
// report.html built from them, for `ecpd verify` (CONTRACT.md).
#include <nlohmann/json.hpp>
#include <string>

#include "verification/campaign.h"

namespace ecpd::reports {

// Now, UTC, ISO 8601 to the second: the date of every output's provenance.
std::string utcTimestamp();

// A controller block with the scenario file's keys and spellings (CONTRACT.md), every
// parameter explicit: verification.json's provenance and tune's tuned.yaml.
nlohmann::json controllerJson(const controller::ControllerConfig& c);

nlohmann::json verificationJson(const verification::Campaign& campaign,
                                const verification::CampaignOutcome& outcome);
// Writes DIR/<scenario>/{trace.csv, budget.csv, summary.json}, then DIR/verification.json
// (each atomically), then DIR/report.html built from those files alone
// (verification_report.h, the code path of `ecpd report DIR`).
void writeVerification(const std::string& dir, const verification::Campaign& campaign,
                       const verification::CampaignOutcome& outcome);

}  // namespace ecpd::reports
