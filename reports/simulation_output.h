#pragma once
// trace.csv and summary.json of one scenario (CONTRACT.md).
#include <nlohmann/json.hpp>
#include <string>

#include "simulation/closed_loop.h"
#include "simulation/scenario.h"

namespace ecpd::reports {

std::string traceCsv(const simulation::RunResult& run);
// budget.csv: per tick, V's change over the tick with the gains held (dV_flow, J), the jump at
// the tick (dV_gain, J), each power-budget term integrated over the tick (J), and the law's
// commanded torque before the effort limits (tau_cmd_<j>, N·m). The evidence of
// lyapunov_identity, beside trace.csv (whose columns CONTRACT.md fixes).
std::string budgetCsv(const simulation::RunResult& run);
// contact_energy.csv (scenarios with contacts): t, then ½ μ v² / L_max of each contact.
std::string contactEnergyCsv(const simulation::Scenario& scenario,
                             const simulation::RunResult& run);
nlohmann::json summaryJson(const simulation::Scenario& scenario, const simulation::RunResult& run);
// Writes DIR/trace.csv, DIR/budget.csv and DIR/summary.json, each atomically.
void writeSimulation(const std::string& dir, const simulation::Scenario& scenario,
                     const simulation::RunResult& run);

}  // namespace ecpd::reports
