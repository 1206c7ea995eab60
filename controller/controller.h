#pragma once
// The controller around the law: energies, gains, stability enforcement, torque (eq. 2.16 /
// A.1.3), effort limits, and the reference clamped to the joint limits, once per control tick
// (sampled-data, the robot's case) or at every instant (the continuous-time law, the proof's).
#include <Eigen/Core>
#include <vector>

#include "controller/adaptive_pd_law.h"
#include "model/dynamics.h"

namespace ecpd::controller {

enum class ControllerType {
  Pd,        // fixed gains kp0, kd0 with gravity compensation (eq. 2.16), the baseline
  Adaptive,  // the law of Appendix A
};

// The algebraic loop: U = ½ q_eᵀ K_p q_e depends on K_p, which depends on r(L = T + U).
enum class EnergyFeedback {
  Previous,  // L_ctrl = T + ½ q_eᵀ K_pp q_e with the previous tick's gains (the robot code)
  Consistent,  // L_ctrl solves L = T + ½ q_eᵀ K_pc(L) q_e (Illinois regula falsi; unique when kp0 ≥ L_lim/n)
};

struct ControllerConfig {
  ControllerType type = ControllerType::Adaptive;
  LawParameters law;  // kp0, kd0 (per joint); the rest for the adaptive law only
  Stability stability = Stability::Ros;
  double eta = 1.0;              // Algorithm 1's step size, 0 < η ≤ 1
  double gain_rise_rate = 0.01;  // N·m/rad added per tick while b > 0 (Stability::Ros)
  EnergyFeedback energy_feedback = EnergyFeedback::Previous;
  double rate_hz = 1000.0;  // > 0: sampled with zero-order hold; 0: continuous-time law
  // |τ_i| ≤ effort_limit_i (N·m) when enabled; +inf where the URDF has none.
  bool torque_limits = true;
  Eigen::VectorXd effort_limit;
  // The reference is clamped to [lower, upper] (enforceJointLimits of Appendix B.3).
  Eigen::VectorXd lower, upper;
  // Continuous joints take the shortest angular distance as their error.
  std::vector<bool> wraps;
};

// q − q_ref, with the joints where `wraps` is true (continuous joints) taken the short way round,
// in [−π, π]; an empty `wraps` wraps none. The second form writes it into `qe` (no allocation
// once qe has the size: a pass over a trace's rows).
Eigen::VectorXd wrappedError(const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& q_ref,
                             const std::vector<bool>& wraps);
void wrappedError(const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& q_ref, const std::vector<bool>& wraps,
                  Eigen::VectorXd& qe);

// Everything one update decided, for the torque and for the trace.
struct ControlUpdate {
  Eigen::VectorXd tau;         // applied: after the effort limits
  Eigen::VectorXd tau_cmd;     // commanded: −K_p q_e − K_d q̇ + G(q)
  Eigen::VectorXd kp, kd;      // the gains applied until the next update
  Eigen::VectorXd q_ref;       // the reference after clamping
  Eigen::VectorXd qe;          // q − q_ref
  double T = 0, U = 0, L = 0;  // J: U with the applied K_p; L = T + U
  double L_ctrl = 0;           // J: the energy the law computed r from
  double r = 1, r_T = 1;       // eqs. 3.8, 3.23 (1 for the PD baseline)
  double a = 0, b = 0, s = 0;  // eqs. 4.14–4.16 (0 for the PD baseline)
  bool enforcement_modified = false;
};

class Controller {
 public:
  // Throws InputError on inconsistent vector sizes.
  Controller(ControllerConfig config, model::Dynamics& dynamics);

  const ControllerConfig& config() const { return config_; }
  bool sampled() const { return config_.rate_hz > 0.0; }
  double period() const { return sampled() ? 1.0 / config_.rate_hz : 0.0; }

  // Before the first tick the robot holds its nominal gains and the error is that at q.
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& q_ref);
  // One tick: computes and remembers the gains (sampled mode); the continuous-time law's
  // evaluate() otherwise. The answer stays valid until the next call of tick() or evaluate().
  const ControlUpdate& tick(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                            const Eigen::VectorXd& q_ref);
  // The continuous-time law at one instant: stateless (no enforcement, consistent energy), a
  // function of (q, q̇, q_ref) alone. It remembers the last state it was asked about and gives
  // that answer again for the same state bit for bit (the integrator's root check at an output
  // instant, the tick there and the energy the step ends with all ask about the same state), so
  // one Controller serves one thread, like the run that owns it.
  // The answer stays valid until the next call of evaluate().
  const ControlUpdate& evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd& q_ref);

  // The position error with the reference clamped (continuous joints wrapped to [−π, π)).
  Eigen::VectorXd positionError(const Eigen::VectorXd& q, const Eigen::VectorXd& q_ref) const;
  Eigen::VectorXd clampReference(const Eigen::VectorXd& q_ref) const;
  void clampReference(const Eigen::VectorXd& q_ref, Eigen::VectorXd& out) const;  // in place

 private:
  // The reference, the error, T and G into u; for the PD baseline the whole update.
  void start(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& q_ref,
             Eigen::VectorXd& G, ControlUpdate& u);
  double consistentEnergy(double T, const Eigen::VectorXd& qe) const;
  void finish(ControlUpdate& u, const Eigen::VectorXd& qd, const Eigen::VectorXd& G) const;

  ControllerConfig config_;
  model::Dynamics& dynamics_;
  // max(K_po, L_lim/n) per joint: U(L) ≤ ½ q_eᵀ diag(kp_bound_) q_e for every r ∈ [0, 1], the
  // upper end of consistentEnergy's bracket.
  Eigen::VectorXd kp_bound_;
  Eigen::VectorXd kp_previous_;
  Eigen::VectorXd qe_previous_;
  // evaluate()'s last state and answer.
  struct Evaluated {
    bool valid = false;
    Eigen::VectorXd q, qd, q_ref;
    ControlUpdate u;
  };
  Evaluated last_;
  LawTerms terms_;        // evaluate()'s, reused
  Eigen::VectorXd G_;     // G(q) of the last tick() or evaluate(), reused
  ControlUpdate ticked_;  // the last sampled tick()'s answer
};

}  // namespace ecpd::controller
