#pragma once
// verification.json, a verdict-table report.html, and one folder per scenario (trace.csv,
// summary.json) for `ecpd verify` (CONTRACT.md).
#include <nlohmann/json.hpp>
#include <string>

#include "verification/campaign.h"

namespace ecpd::reports {

nlohmann::json verificationJson(const verification::Campaign& campaign,
                                const verification::CampaignOutcome& outcome);
// The verdict table as a self-contained HTML page (plots per scenario: the verification issue).
std::string verdictHtml(const nlohmann::json& verification);
void writeVerification(const std::string& dir, const verification::Campaign& campaign,
                       const verification::CampaignOutcome& outcome);

}  // namespace ecpd::reports
