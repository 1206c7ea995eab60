#pragma once
// verification.json, one folder per scenario (trace.csv, budget.csv, summary.json) and the
// report.html built from them, for `ecpd verify` (CONTRACT.md).
#include <nlohmann/json.hpp>
#include <string>

#include "verification/campaign.h"

namespace ecpd::reports {

nlohmann::json verificationJson(const verification::Campaign& campaign,
                                const verification::CampaignOutcome& outcome);
// Writes DIR/<scenario>/{trace.csv, budget.csv, summary.json}, then DIR/verification.json
// (each atomically), then DIR/report.html built from those files alone
// (verification_report.h, the code path of `ecpd report DIR`).
void writeVerification(const std::string& dir, const verification::Campaign& campaign,
                       const verification::CampaignOutcome& outcome);

}  // namespace ecpd::reports
