#pragma once
// trace.csv and summary.json of one scenario (CONTRACT.md).
#include <nlohmann/json.hpp>
#include <string>

#include "verification/closed_loop.h"
#include "verification/scenario.h"

namespace ecpd::reports {

std::string traceCsv(const verification::RunResult& run);
nlohmann::json summaryJson(const verification::Scenario& scenario,
                           const verification::RunResult& run);
// Writes DIR/trace.csv and DIR/summary.json, each atomically.
void writeSimulation(const std::string& dir, const verification::Scenario& scenario,
                     const verification::RunResult& run);

}  // namespace ecpd::reports
