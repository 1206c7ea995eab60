#pragma once
// Whether any gains can hold a scenario's energy limit: a push whose torque on a joint, with
// gravity's, exceeds that joint's effort limit accelerates the arm whatever the controller
// does (the law's torque saturates), so the energy limit is out of reach there.
#include <string>
#include <vector>

#include "simulation/scenario.h"

namespace ecpd::tuning {

struct JointMargin {
  std::string joint;
  double external_Nm = 0;  // |Jᵀ F| on the joint at the start pose, the push at full magnitude
  double holding_Nm = 0;   // |G(q0) − Jᵀ F|: the torque that holds the start pose against both
  double effort_Nm = 0;    // the URDF effort limit
  double margin_Nm = 0;    // effort − holding (< 0: cannot be held)
};

struct Feasibility {
  std::string scenario;
  bool reachable = true;  // every joint's margin ≥ 0 (always, without effort limits)
  JointMargin worst;      // the joint with the smallest margin relative to its effort limit
  std::string message;    // one sentence: which joint, how much, and what it means
};

// At the start pose, for the scenario's pushes together at their peak magnitude (a tangent
// push's direction taken at the start pose). Throws InputError for a scenario the model rejects.
Feasibility checkFeasibility(const simulation::Scenario& scenario);

}  // namespace ecpd::tuning
