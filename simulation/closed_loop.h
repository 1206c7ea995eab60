#pragma once
// Scenario in, trace out: the plant (the Simbody arm with friction, joint stops and pushes)
// under the controller, integrated between control ticks with the integrator restarted at
// every tick and every disturbance switch.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "integrators/integrator.h"
#include "simulation/scenario.h"
#include "simulation/trace.h"

namespace ecpd::simulation {

// One row of trace.csv (CONTRACT.md), as the closed loop builds it before appending it to the
// run's Trace (trace.h), which holds its fields under these names: a control tick (or an output instant, continuous law).
// The power budget of V = ½ q̇ᵀ M q̇ + ½ q_eᵀ K_p q_e over one tick (J): with the gains held and
// Ṁ − 2C skew, dV/dt = −q̇ᵀK_d q̇ (the proof's eq. 4.10 within a tick) plus one power for each
// assumption of the proof a real run breaks. At the tick itself V jumps by ½ q_eᵀ ΔK_p q_e
// (the proof's ½ q_eᵀ K̇_p q_e, integrated).
enum BudgetTerm {
  kDamping,     // −q̇ᵀ K_d q̇
  kGravity,     // q̇ᵀ (G_controller − G_plant): gravity-model error (mass_scale)
  kSampling,    // q̇ᵀ (τ_cmd at the tick − τ_cmd now): the zero-order hold
  kSaturation,  // q̇ᵀ (τ_applied − τ_cmd) at the tick: the effort limits
  kExternal,    // q̇ᵀ τ_ext: the pushes
  kFriction,    // q̇ᵀ τ_friction
  kStops,       // q̇ᵀ τ_stops
  kGainRate,  // ½ q_eᵀ K̇_p q_e: the continuous-time law's gains move with the state (0 when sampled)
  kBudgetTerms
};
const char* budgetTermName(int term);

struct TraceRow {
  double t = 0;
  Eigen::VectorXd q, qd, q_ref, tau, kp, kd;
  Eigen::VectorXd
      tau_cmd;  // the law's torque before the effort limits (the report; not in trace.csv)
  double T = 0, U = 0, L = 0, L_ctrl = 0, r = 1, r_T = 1, a = 0, b = 0, s = 0;
  double V = 0, Vdot_formula = 0, Vdot_measured = 0, P_ext = 0;
  double stop_energy = 0;  // J held in the joint-limit stops (not part of L)
  // Over the tick that starts here (sampled control only; zero for the last row and for the
  // continuous-time law): V just before the next tick minus V here, and its budget.
  double dV_flow = 0;
  double budget[kBudgetTerms] = {};
  double dV_gain = 0;  // the jump of V at this tick, ½ q_eᵀ (K_p − K_p,previous) q_e
  // The jumps of V at reference steps strictly inside the tick (part of dV_flow): q_e jumps
  // with q_ref while q, q̇ and the held gains do not. A step on the next tick is not in it.
  double dV_reference = 0;
};

struct RunSummary {
  double peak_energy_J = 0, peak_kinetic_J = 0, peak_potential_J = 0;
  // NaN when the crossings were not located (runScenario's locate_crossings off); the two
  // below are then empty.
  double time_over_limit_s = 0;
  std::optional<double> first_limit_crossing_s;
  std::vector<double> limit_crossings_s;  // every crossing of L = L_lim, up or down
  Eigen::VectorXd max_abs_error_rad, peak_torque_Nm;
  std::optional<double> settle_time_s;  // from the end of the last disturbance
  double peak_stop_energy_J = 0;
  integrators::Statistics integrator;
  double wall_s = 0;
  std::string failure;  // non-empty: the integrator gave up at trace.back().t
};

struct RunResult {
  std::vector<std::string> joints;
  Trace trace;  // rows of TraceRow, in a temporary file (simulation/trace.h)
  RunSummary summary;
  bool budgeted = false;  // TraceRow::budget and dV_flow were integrated (see runScenario)
};

// Joint-limit stops: a compliant spring-damper beyond each URDF position limit,
// τ = −k x − c ẋ (only while penetrating, and never pulling), with x the penetration.
struct StopModel {
  double stiffness = 2000.0;  // N·m/rad: 2 N·m per mrad, stiff against gravity and pushes
  double damping = 20.0;      // N·m·s/rad: about critical for the lightest distal link
};

// The scenario's controller with the limits of the URDF it runs on (effort, position, which
// joints wrap): what runScenario gives the controller.
controller::ControllerConfig controllerConfig(const Scenario& sc, const model::Chain& chain);

// Runs the scenario; throws InputError for inputs the model rejects. An integrator failure
// does not throw: the result holds what was computed and summary.failure says why.
// `power_budget`: integrate the power budget's quadratures (lyapunov_identity's evidence); off,
// the continuous-time law runs 1.7× faster (the tuner's simulations). `locate_crossings`: find
// the instants where L crosses L_lim (an event function evaluated at every step, which costs a
// law evaluation there); off, the summary's time over the limit is NaN and its crossings are
// left empty, and nothing else changes: the steps are the same.
RunResult runScenario(const Scenario& scenario, const StopModel& stops = {},
                      bool power_budget = true, bool locate_crossings = true);

}  // namespace ecpd::simulation
