#pragma once
// A tuning file (YAML): which law parameters Ipopt tunes, within which bounds, from which start,
// against which training scenarios, with which objective weights; and the held-out validation
// scenarios the result is verified on.
//
//   name: tune-thesis
//   training: [train-30N.yaml, ...]        # files (relative to this file) or inline scenarios
//   validation: [validate-40N.yaml, ...]
//   parameters:                            # any of alpha, beta, kd_max, eta, gain_rise_rate
//     alpha:  {lower: 1.5, upper: 40}      # start: default the training scenarios' own value
//     beta:   {lower: 0.05, upper: 0.76}
//     kd_max: {lower: 0, upper: 60, per_joint: false}
//   objective: {settle: 1, compliance: 0, peak_torque: 0, excess: 10}
//   constraints: {energy: true, min_compliance_rad: 0.3}
//   smooth_max_sharpness: 1000             # κ·L_lim of the smooth maximum of L
//   limits: {max_iterations: 20, max_wall_s: 120}
#include <optional>
#include <string>
#include <vector>

#include "simulation/scenario.h"

namespace ecpd::tuning {

struct TunedParameter {
  std::string name;  // alpha | beta | kd_max | eta | gain_rise_rate
  double lower = 0.0, upper = 0.0;
  std::vector<double> start;  // one value, or one per joint (kd_max with per_joint)
  bool per_joint = false;
};

// Weights of the objective's terms, each normalised by its value at the start point (so a
// weight of 1 means "as important as the start point's value of this term").
struct ObjectiveWeights {
  double settle = 1.0;  // ∫ (t − t_end) q_e² dt after the last push: the settle-time surrogate
  double compliance = 0.0;   // −(deflection during the push): larger deflection is softer
  double peak_torque = 0.0;  // smooth maximum of |τ| over joints and time
  double excess = 10.0;      // energy excess over L_lim on scenarios the limit is out of reach for
};

struct TuningSpec {
  std::string source;
  std::string name;
  std::vector<simulation::Scenario> training, validation;
  std::vector<TunedParameter> parameters;
  ObjectiveWeights weights;
  bool energy_constraint = true;
  std::optional<double> min_compliance_rad;
  double smooth_max_sharpness = 1000.0;
  int max_iterations = 20;
  double max_wall_s = 120.0;
};

// Reads and validates (bounds: α > 1, 0 < β < L_lim of every scenario, 0 ≤ kd_max, 0 < η ≤ 1,
// gain_rise_rate ≥ 0; start inside the bounds). Throws InputError naming the file and field.
TuningSpec loadTuningSpec(const std::string& path);
// The same from the file's text; `path` names it and locates its scenario files.
TuningSpec parseTuningSpec(const std::string& text, const std::string& path);

}  // namespace ecpd::tuning
