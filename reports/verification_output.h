#pragma once
// verification.json, a verdict-table report.html, and one folder per scenario (trace.csv,
// summary.json) for `ecpd verify` (CONTRACT.md).
#include <nlohmann/json.hpp>
#include <string>

#include "verification/campaign.h"

namespace ecpd::reports {

nlohmann::json verificationJson(const verification::Campaign& campaign,
                                const verification::CampaignOutcome& outcome);
// The report as a self-contained HTML page: the verdict table, provenance, then `panels`
// (each scenario's figures, inline SVG drawn by gnuplot).
std::string verdictHtml(const nlohmann::json& verification, const std::string& panels);
void writeVerification(const std::string& dir, const verification::Campaign& campaign,
                       const verification::CampaignOutcome& outcome);

}  // namespace ecpd::reports
