#pragma once
// The properties ecpd verifies on a closed-loop run (ARCHITECTURE.md, "What verification
// computes"), each with a pass/fail, a value, the limit it is held to, and the evidence in
// words. Every check has a test with an input built to break it.
#include <functional>
#include <string>
#include <vector>

#include "model/robot_model.h"
#include "simulation/closed_loop.h"
#include "simulation/scenario.h"

namespace ecpd::verification {

struct PropertyResult {
  std::string id;  // energy_bound, stability_condition, ...
  std::string scenario;
  bool pass = false;
  double value = 0.0;  // the measured quantity (units in `detail`)
  double limit = 0.0;  // what it is held to
  std::string detail;
};

// q_e = q − q_ref of a trace row as the controller forms it: the scenario's continuous joints
// (Scenario::wraps) take the short way round, in [−π, π] (rad).
Eigen::VectorXd positionError(const simulation::Scenario& sc, const simulation::TraceView& row);

// b of eq. 4.15 with the gains actually applied over a tick of dt seconds:
// ½ q_eᵀ (K_p,k − K_p,k−1)/dt q_e, q_e at tick k (W).
double appliedB(const simulation::Scenario& sc, const simulation::TraceView& now,
                const simulation::TraceView& before, double dt);

// max_t L(t) ≤ L_lim (J): value = peak L, limit = L_lim; detail: time over, first crossing.
PropertyResult energyBound(const simulation::Scenario& sc, const simulation::RunResult& run);

// a > b at every tick (eq. 4.11) with the gains actually applied: b = ½ q_eᵀ (K_p,k − K_p,k−1)/dt q_e.
// value = ticks where b > a (beyond rounding), limit 0; detail: how often, how
// badly (largest b − a, W), and in how many of them V rose over the tick.
PropertyResult stabilityCondition(const simulation::Scenario& sc, const simulation::RunResult& run);

// The Lyapunov identity along the run (sampled control): over every tick, V's change with the
// gains held equals the power budget of closed_loop.h integrated over the tick — the proof's
// −q̇ᵀK_d q̇ plus the terms for each broken assumption. value = the largest residual in units of
// its tolerance (1e4·rtol of the tick's Σ|terms| + 100·atol J), limit 1;
// detail: the totals of each term over the run and of the gain jumps, i.e. which assumption of
// the proof the run breaks and by how much. Ticks with a reference step inside are skipped.
PropertyResult lyapunovIdentity(const simulation::Scenario& sc, const simulation::RunResult& run);

// K_p ≻ 0 and K_d ⪰ 0 at every tick: value = the smallest K_p seen (N·m/rad), limit 0.
// V bounds the error only while K_p stays away from 0.
PropertyResult gainPositivity(const simulation::Scenario& sc, const simulation::RunResult& run);

// The error is back inside the settle band after the last disturbance: value = settle time (s),
// limit = the time left after the last disturbance ended. Fails when it never settles; passes
// trivially (value 0) for a scenario without `settle`.
PropertyResult convergence(const simulation::Scenario& sc, const simulation::RunResult& run);

// ISO/TS 15066's transferred energy at each of the scenario's contacts (CONTRACT.md): at every
// tick, with v = J q̇ the point's velocity, u = v/|v|, m_R = 1/(uᵀ J M⁻¹ Jᵀ u) the plant's
// effective mass along u (armature and mass_scale included) and m_H the region's effective
// body mass, E = ½ μ |v|² with μ = (1/m_R + 1/m_H)⁻¹, held to the region's L_max = F²/(2k).
// value = the largest E / L_max over ticks and contacts, limit 1; detail: the worst contact,
// tick, speed, masses and the permissible speed there. Passes trivially (value 0) without
// contacts. `plant` may be given (tests do); by default it is built from the scenario.
struct ContactEnergySample {  // one tick of one contact
  double t = 0, speed_m_s = 0, robot_mass_kg = 0, reduced_mass_kg = 0, energy_J = 0, ratio = 0;
};
ContactEnergySample contactEnergyAt(const simulation::ContactPoint& contact,
                                    model::RobotWorkspace& plant, const simulation::TraceView& row);
// Every tick of every contact: series[c][k] for contact c at trace row k (empty without contacts).
std::vector<std::vector<ContactEnergySample>> contactEnergySeries(
    const simulation::Scenario& sc, const simulation::RunResult& run,
    model::RobotWorkspace* plant = nullptr);
PropertyResult contactEnergy(const simulation::Scenario& sc, const simulation::RunResult& run,
                             model::RobotWorkspace* plant = nullptr);

// Structural checks of the model along the trajectory (every `stride`-th tick) and at
// `random_configs` configurations inside the joint limits (fixed seed): skew symmetry of
// Ṁ − 2C, C q̇ = c, M ≻ 0. `coriolis_matrix` may be replaced (tests do, with a wrong C).
using CoriolisMatrixFn =
    std::function<Eigen::MatrixXd(const Eigen::VectorXd& q, const Eigen::VectorXd& qd)>;
struct StructuralChecks {
  PropertyResult skew_symmetry;  // value = largest ‖N + Nᵀ‖/(‖Ṁ‖ + 2‖C‖), limit 1e-9
  PropertyResult coriolis_consistency;  // value = largest ‖Cq̇ − c‖/max(‖Cq̇‖, ‖c‖), limit 1e-9
  PropertyResult mass_matrix_pd;  // value = smallest eigenvalue of M (kg·m²), limit 0
};
StructuralChecks structuralChecks(const simulation::Scenario& sc, const simulation::RunResult& run,
                                  model::RobotWorkspace& robot, int stride = 20,
                                  int random_configs = 100,
                                  const CoriolisMatrixFn& coriolis_matrix = nullptr);

}  // namespace ecpd::verification
