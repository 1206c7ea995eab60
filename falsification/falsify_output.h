#pragma once
// The outputs of `ecpd falsify` (CONTRACT.md): DIR/falsification.json, DIR/worst/ (the worst
// case's scenario.yaml, trace.csv, budget.csv, summary.json), DIR/counterexamples/ (one
// scenario file per violating sampled run and a campaign.yaml listing them with the worst case,
// for `ecpd verify`), and DIR/report.html.
#include <nlohmann/json.hpp>
#include <string>

#include "falsification/falsify.h"

namespace ecpd::falsification {

// Everything outside "provenance" depends only on the spec and the seed.
nlohmann::json falsificationJson(const FalsifySpec& spec, const FalsifyOutcome& outcome);

// The statement the report opens with, in words.
std::string coverageStatement(const FalsifySpec& spec, const FalsifyOutcome& outcome);

// Writes every output (the old worst/ and counterexamples/ are replaced whole). Re-runs the
// worst case for its panels and checks that it reproduces its recorded peak energy bit for bit
// (NumericalError otherwise).
void writeFalsification(const std::string& dir, const FalsifySpec& spec,
                        const FalsifyOutcome& outcome);

}  // namespace ecpd::falsification
