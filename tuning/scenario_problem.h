#pragma once
// The tuning problem on closed-loop scenarios, as a BlackBoxProblem: one case per training
// scenario (one simulation each), the objective and constraints of the tuning file.
#include <vector>

#include "simulation/closed_loop.h"
#include "tuning/black_box_tuner.h"
#include "tuning/feasibility.h"
#include "tuning/tuning_spec.h"

namespace ecpd::tuning {

// What one simulation yields for the tuner (the measures vector's layout).
enum Measure {
  kSmoothPeakEnergy,  // J: smooth maximum of L over the run, ≥ max L (see measuresOf)
  kPeakEnergy,        // J: max L, for the record
  kSettleSurrogate,  // s²: ∫ (t − t_end) (q_e,j / u)² dt after the last push (j: the settle joint; u: the
                     // settle band's reference, the deflection or |q_ref,j|)
  kDeflection,  // rad: smooth maximum of |q_e,j| while pushed
  kPeakTorque,  // N·m: smooth maximum of |τ| over joints and time
  kMeasureCount
};

// The measures of one run (sharpness: κ·L_lim of the energy's smooth maximum).
std::vector<double> measuresOf(const simulation::Scenario& sc, const simulation::RunResult& run,
                               double sharpness);

// The scenario with the tuning file's parameters set to x (layout of parametersOf).
simulation::Scenario withParameters(const simulation::Scenario& sc, const TuningSpec& spec,
                                    const std::vector<double>& x);

// The flattened parameters (kd_max per joint becomes one per joint, named kd_max[<joint name>]).
std::vector<Parameter> parametersOf(const TuningSpec& spec);
std::vector<double> startOf(const TuningSpec& spec);

class ScenarioTuningProblem : public BlackBoxProblem {
 public:
  // `reachable[k]`: training scenario k's energy limit can be held (feasibility.h); `at_start`:
  // every training scenario's measures at the start point, which normalise the objective terms.
  ScenarioTuningProblem(const TuningSpec& spec, std::vector<bool> reachable,
                        std::vector<std::vector<double>> at_start);

  std::size_t caseCount() const override { return spec_.training.size(); }
  std::vector<double> evaluateCase(const std::vector<double>& x, std::size_t k) const override;
  double objective(const std::vector<double>& x,
                   const std::vector<std::vector<double>>& m) const override;
  std::vector<double> constraints(const std::vector<double>& x,
                                  const std::vector<std::vector<double>>& m) const override;
  // Peak energy ≤ L_lim per reachable training scenario (through the smooth maximum), and
  // −deflection ≤ −min_compliance per training scenario when asked for.
  std::vector<ConstraintSpec> constraintSpecs() const;

 private:
  const TuningSpec& spec_;
  std::vector<bool> reachable_;
  std::vector<std::vector<double>> at_start_;
};

}  // namespace ecpd::tuning
