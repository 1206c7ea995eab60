#pragma once
// verification.json, one folder per scenario (trace.csv, budget.csv, summary.json) and the
// report.html built from them, for `ecpd verify` (CONTRACT.md).
#include <functional>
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

// The two halves of writeVerification, for a campaign whose folders are written as it runs:
// DIR/<scenario>/ of one scenario, then (once every folder is there) DIR/verification.json and
// DIR/report.html. Together they write the same bytes as writeVerification.
void writeScenarioFolder(const std::string& dir, const verification::ScenarioOutcome& outcome);
void writeVerificationSummary(const std::string& dir, const verification::Campaign& campaign,
                              const verification::CampaignOutcome& outcome);

// Runs the campaign (verification::runCampaign, on `threads` threads, 0 = one per core) and
// writes its output into DIR as writeVerification does, each scenario's folder inside the pool
// as soon as its runs and properties are done. DIR is a staging folder (OutputFolder): on any
// failure this throws, and what it wrote goes with the staging folder.
verification::CampaignOutcome runAndWriteVerification(
    const std::string& dir, const verification::Campaign& campaign, unsigned threads = 0,
    const std::function<void(const std::string&)>& finished = {});

}  // namespace ecpd::reports
