#pragma once
// Scenario in, trace out: the plant (the Simbody arm with friction, joint stops and pushes)
// under the controller, integrated between control ticks with the integrator restarted at
// every tick and every disturbance switch.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "integrators/integrator.h"
#include "verification/scenario.h"

namespace ecpd::verification {

// One row of trace.csv (CONTRACT.md): a control tick (or an output instant, continuous law).
struct TraceRow {
  double t = 0;
  Eigen::VectorXd q, qd, q_ref, tau, kp, kd;
  double T = 0, U = 0, L = 0, L_ctrl = 0, r = 1, r_T = 1, a = 0, b = 0, s = 0;
  double V = 0, Vdot_formula = 0, Vdot_measured = 0, P_ext = 0;
  double stop_energy = 0;  // J held in the joint-limit stops (not part of L)
};

struct RunSummary {
  double peak_energy_J = 0, peak_kinetic_J = 0, peak_potential_J = 0;
  double time_over_limit_s = 0;
  std::optional<double> first_limit_crossing_s;
  std::vector<double> limit_crossings_s;  // every crossing of L = L_lim, up or down
  Eigen::VectorXd max_abs_error_rad, peak_torque_Nm;
  std::optional<double> settle_time_s;    // from the end of the last disturbance
  double peak_stop_energy_J = 0;
  integrators::Statistics integrator;
  double wall_s = 0;
  std::string failure;  // non-empty: the integrator gave up at trace.back().t
};

struct RunResult {
  std::vector<std::string> joints;
  std::vector<TraceRow> trace;
  RunSummary summary;
};

// Joint-limit stops: a compliant spring-damper beyond each URDF position limit,
// τ = −k x − c ẋ (only while penetrating, and never pulling), with x the penetration.
struct StopModel {
  double stiffness = 2000.0;  // N·m/rad: 2 N·m per mrad, stiff against gravity and pushes
  double damping = 20.0;      // N·m·s/rad: about critical for the lightest distal link
};

// Runs the scenario; throws InputError for inputs the model rejects. An integrator failure
// does not throw: the result holds what was computed and summary.failure says why.
RunResult runScenario(const Scenario& scenario, const StopModel& stops = {});

}  // namespace ecpd::verification
