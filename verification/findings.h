#pragma once
// What a campaign finds about the law itself, computed from the runs (not asserted), and the
// thesis's claims set beside ecpd's numbers. Both go into verification.json and the report.
#include <optional>
#include <string>
#include <vector>

namespace ecpd::verification {

// One computed observation on one scenario, e.g. how far L_ctrl departs from L after a
// reference step. `value` is in `unit`; `text` is the sentence the report prints.
struct Finding {
  std::string
      id;  // algorithm1_negative_s | lctrl_departure_after_reference_step | energy_while_gains_recover
  std::string scenario;
  std::string title;
  std::optional<double> value;
  std::string unit;
  std::string text;
};

// A claim of the thesis, as a campaign file's `claims` entry writes it:
//   {claim: text, scenario: name, quantity: Q, above: x | below: x | within: [lo, hi],
//    thesis: number (optional), why: text (optional)}
struct ClaimSpec {
  std::string claim;
  std::string scenario;
  std::string quantity;
  std::string op;             // above | below | within
  double lo = 0.0, hi = 0.0;  // above: lo; below: hi; within: [lo, hi]
  std::optional<double> thesis;
  std::string why;
};

// A claim of the thesis (from the campaign file's `claims`), checked on one scenario's run:
// `ecpd` is the value ecpd measured for `quantity`, `holds` whether it satisfies the claim's
// condition, `why` the campaign author's explanation (shown beside the result).
struct ClaimCheck {
  std::string claim;
  std::string scenario;
  std::string
      quantity;  // peak_energy_J | peak_potential_J | time_over_limit_s | settle_time_s | deflection_rad | peak_stop_energy_J
  std::string condition;         // e.g. "> 0.8", "< 0.8", "within [0.9, 1.1]"
  std::optional<double> thesis;  // the thesis's number, where it gives one
  std::optional<double> ecpd;    // null where the quantity does not exist (never settled)
  bool holds = false;
  std::string why;
};

struct ScenarioOutcome;  // campaign.h

// The quantities a claim may name, as the report defines them.
const std::vector<std::string>& claimQuantities();

std::vector<Finding> computeFindings(const std::vector<ScenarioOutcome>& scenarios);
std::vector<ClaimCheck> checkClaims(const std::vector<ClaimSpec>& claims,
                                    const std::vector<ScenarioOutcome>& scenarios);

}  // namespace ecpd::verification
