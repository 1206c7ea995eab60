#pragma once
// `ecpd tune`: feasibility first, then Ipopt over the tuning file's parameters, then the tuned
// parameters re-verified on the training and the held-out validation scenarios.
#include <functional>
#include <string>
#include <vector>

#include "tuning/black_box_tuner.h"
#include "tuning/feasibility.h"
#include "tuning/tuning_spec.h"
#include "verification/campaign.h"

namespace ecpd::tuning {

// One scenario before (the start point) and after (the tuned parameters).
struct ScenarioComparison {
  std::string scenario;
  std::string set;  // training | validation
  double energy_limit_J = 0;
  simulation::Scenario scenario_before;  // with the start point's parameters
  simulation::RunResult before, after;
};

struct TuneOutcome {
  std::vector<Feasibility> feasibility;  // per training scenario
  std::vector<Parameter> parameters;     // flattened (kd_max[i] per joint)
  std::vector<ConstraintSpec> constraints;
  TuningResult result;
  std::vector<double> tuned;  // x_final when Ipopt succeeded, else x_best (the best point found)
  bool optimizer_succeeded = false;
  std::vector<ScenarioComparison> comparisons;  // training, then validation
  verification::Campaign campaign;              // training + validation with the tuned parameters
  verification::CampaignOutcome verification;
  std::size_t simulations = 0;  // every closed-loop run, the verification's included
  double wall_s = 0;
};

// Throws InputError for inputs the model rejects; every optimizer outcome is in the result.
// `step`, when given, is called as each stage ends (the start point's runs, each Ipopt
// iteration, each re-verified scenario) with what it was: progress. The number of steps is
// at most progressSteps(spec).
TuneOutcome runTuning(const TuningSpec& spec, unsigned threads = 0,
                      const std::function<void(const std::string&)>& step = {});
std::size_t progressSteps(const TuningSpec& spec);

}  // namespace ecpd::tuning
