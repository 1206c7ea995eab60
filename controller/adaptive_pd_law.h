#pragma once
// The adaptive PD law of the thesis, Appendix A, term by term, with the stability enforcement
// variants beside it (Algorithm 1 of section 4.2.3 and the robot code of Appendix B.2).
// Per-joint vectors are Eigen column vectors; products written "·" in the thesis are
// element-wise here (eqs. 3.9, 3.15), and diag() (eq. 3.4) is implicit: a gain vector is the
// diagonal of its gain matrix.
#include <Eigen/Core>

namespace ecpd::controller {

// Appendix A.0: the nominal gains and the parameters that shape the behaviour.
// The initialisers are the scenario file's defaults (CONTRACT.md, "Scenario file").
struct LawParameters {
  // A scenario that leaves a gain out takes the same value on every joint.
  static constexpr double kDefaultKp0 = 10.0;    // N·m/rad
  static constexpr double kDefaultKd0 = 6.0;     // N·m·s/rad
  static constexpr double kDefaultKdMax = 20.0;  // N·m·s/rad
  // β left out: the default below, but at most this fraction of a given L_lim (so β < L_lim).
  static constexpr double kDefaultBetaFractionOfLimit = 0.75;

  Eigen::VectorXd kp0;        // K_po, nominal proportional gains, N·m/rad (eq. 3.6)
  Eigen::VectorXd kd0;        // K_do, nominal derivative gains, N·m·s/rad (eq. 3.7)
  Eigen::VectorXd kd_max;     // K_dmax, derivative gains at high kinetic energy (eq. 3.24)
  double energy_limit = 0.8;  // L_lim, J
  double alpha = 10.0;        // α > 1, sharpness of the cut-off (eq. 3.8)
  double beta = 0.6;          // β < L_lim, energy (J) near which the gains change (eq. 3.8)
};

// r = 1 / (1 + (L/β)^α)                                  (eq. 3.8; r_T with T, eq. 3.23)
double dissipation(double energy, double alpha, double beta);

// Every term of Appendix A.1 at one instant, for the trace and the tests.
struct LawTerms {
  double r = 1.0;       // eq. 3.8, from the total energy L
  double r_T = 1.0;     // eq. 3.23, from the kinetic energy T
  Eigen::VectorXd p1;   // r K_po + (1 − r) L_lim/n                          (eq. 3.11)
  Eigen::VectorXd p2;   // 1 / (1 + (1 − r) q_e²)                           (eq. 3.12)
  Eigen::VectorXd kpc;  // K_pc = p1 · p2                                     (eq. 3.9)
  Eigen::VectorXd d1;   // r K_do                                            (eq. 3.17)
  Eigen::VectorXd d2;   // 1 / (1 + (1 − r) q̇²), joint velocity q̇, not q̇_e (eq. 3.18)
  Eigen::VectorXd d3;   // (1 − r_T) K_dmax                                  (eq. 3.24)
  Eigen::VectorXd kdc;  // K_dc = d1 · d2 + d3                               (eq. 3.25)
};

// Appendix A.1 for total energy L (J), kinetic energy T (J), position error q_e = q − q_r
// (rad) and joint velocity q̇ (rad/s). The second form fills `terms` in place (no allocation once
// its vectors have the size: the continuous-time law evaluates it at every right-hand side).
LawTerms adaptiveGains(const LawParameters& law, double L, double T, const Eigen::VectorXd& qe,
                       const Eigen::VectorXd& qd);
void adaptiveGains(const LawParameters& law, double L, double T, const Eigen::VectorXd& qe,
                   const Eigen::VectorXd& qd, LawTerms& terms);

// U = ½ q_eᵀ K_pc(L) q_e (eq. 3.22 with 3.9–3.12) for a trial total energy L: the function the
// consistent energy feedback solves L = T + U(L) with, without forming the other terms.
double potentialEnergy(const LawParameters& law, double L, const Eigen::VectorXd& qe);

// --- Stability enforcement: the rule that limits how fast K_p may rise ------------------
//
// Lyapunov function V = ½ q̇_eᵀ M q̇_e + ½ q_eᵀ K_p q_e (eq. 4.7) has, for constant q_r, exact
// gravity compensation and no external force, V̇ = −q̇_eᵀ K_d q̇_e + ½ q_eᵀ K̇_p q_e (eq. 4.10),
// negative when a > b (eq. 4.11) with
//   a = q̇_eᵀ K_dc q̇_e (4.14),  K̇_p = (K_pc − K_pp)/dt (4.13),  b = ½ q_eᵀ K̇_p q_e (4.15),
//   s = a / b (4.16),
// K_pp the previous tick's gains and dt the controller period. Each variant returns the gains
// actually applied, K'_pc. They are implemented exactly as written, even where that looks
// wrong; the verification reports what they do.
enum class Stability {
  // Algorithm 1 (section 4.2.3): if s > 1 keep K_pc; else (s ≤ 1) K'_pc = η(s K_pc + (1−s) K_pp)
  // (eq. 4.17), evaluated as η(K_pp + s(K_pc − K_pp)). As written: when the law lowers the
  // gains (b < 0, so s < 0) the "else" branch extrapolates beyond K_pp, raising them; η < 1
  // scales the whole gain, not only its rise. (a = 0 gives s = ±0, which holds K_pp.)
  // s = a/b with b = 0 is ±inf (a > 0: kept) or NaN (a = 0), where neither branch of
  // Algorithm 1 applies and K_pc is kept.
  Thesis,
  // Appendix B.2 (the robot code): b = 0 → keep K_pp; b > 0 → K_pp + gain_rise_rate on every
  // joint, whatever a is; b < 0 → K_pc. q̇_e there is the finite difference of the error.
  Ros,
  // No enforcement: K'_pc = K_pc.
  None,
};
const char* toString(
    Stability stability);  // "thesis" | "ros" | "none", as the scenario file names it

struct StabilityInput {
  Eigen::VectorXd kpc;     // K_pc from the law
  Eigen::VectorXd kpp;     // K_pp, the gains applied over the previous tick
  Eigen::VectorXd kdc;     // K_dc from the law
  Eigen::VectorXd qe;      // q_e
  Eigen::VectorXd qe_dot;  // q̇_e as the variant defines it (see controller.h)
  double dt = 0.0;         // controller period, s
};

struct StabilityOutcome {
  Eigen::VectorXd kp;     // K'_pc, the gains applied over the coming tick
  double a = 0.0;         // eq. 4.14
  double b = 0.0;         // eq. 4.15, with the law's K_pc (before enforcement)
  double s = 0.0;         // eq. 4.16 (may be ±inf or NaN, see above)
  bool modified = false;  // the enforcement changed K_pc
};

// Algorithm 1, eqs. 4.13–4.17.
StabilityOutcome enforceAlgorithm1(const StabilityInput& in, double eta);
// Appendix B.2, lines 2–21.
StabilityOutcome enforceRobotCode(const StabilityInput& in, double gain_rise_rate);
// No enforcement (a, b, s still computed for the record).
StabilityOutcome enforceNothing(const StabilityInput& in);

}  // namespace ecpd::controller
