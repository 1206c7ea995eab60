#pragma once
// trace.csv and summary.json of one scenario (CONTRACT.md).
#include <nlohmann/json.hpp>
#include <string>

#include "verification/closed_loop.h"
#include "verification/scenario.h"

namespace ecpd::reports {

std::string traceCsv(const verification::RunResult& run);
// budget.csv: per tick, V's change over the tick with the gains held (dV_flow, J), the jump at
// the tick (dV_gain, J), each power-budget term integrated over the tick (J), and the law's
// commanded torque before the effort limits (tau_cmd_<j>, N·m). The evidence of
// lyapunov_identity, beside trace.csv (whose columns CONTRACT.md fixes).
std::string budgetCsv(const verification::RunResult& run);
nlohmann::json summaryJson(const verification::Scenario& scenario,
                           const verification::RunResult& run);
// Writes DIR/trace.csv, DIR/budget.csv and DIR/summary.json, each atomically.
void writeSimulation(const std::string& dir, const verification::Scenario& scenario,
                     const verification::RunResult& run);

}  // namespace ecpd::reports
