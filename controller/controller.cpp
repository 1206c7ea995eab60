#include "controller/controller.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>

#include "common/errors.h"

namespace ecpd::controller {

Controller::Controller(ControllerConfig config, model::Dynamics& dynamics)
    : config_(std::move(config)), dynamics_(dynamics) {
  const int n = dynamics_.dof();
  const auto need = [n](const Eigen::VectorXd& v, const char* what) {
    if (v.size() != n)
      throw InputError(fmt::format("controller.{}: {} value(s), expected {} (one per joint)", what,
                                   v.size(), n));
  };
  need(config_.law.kp0, "kp0");
  need(config_.law.kd0, "kd0");
  if (config_.type == ControllerType::Adaptive) need(config_.law.kd_max, "kd_max");
  const Eigen::VectorXd inf = Eigen::VectorXd::Constant(n, INFINITY);
  if (config_.effort_limit.size() == 0) config_.effort_limit = inf;
  if (config_.lower.size() == 0) config_.lower = -inf;
  if (config_.upper.size() == 0) config_.upper = inf;
  if (config_.wraps.empty()) config_.wraps.assign(n, false);
  need(config_.effort_limit, "effort limits");
  need(config_.lower, "lower limits");
  need(config_.upper, "upper limits");
  kp_previous_ = config_.law.kp0;
  qe_previous_ = Eigen::VectorXd::Zero(n);
  kp_bound_ = config_.law.kp0.cwiseMax(Eigen::VectorXd::Constant(n, config_.law.energy_limit / n));
}

Eigen::VectorXd Controller::clampReference(const Eigen::VectorXd& q_ref) const {
  Eigen::VectorXd out;
  clampReference(q_ref, out);
  return out;
}

void Controller::clampReference(const Eigen::VectorXd& q_ref, Eigen::VectorXd& out) const {
  out = q_ref.cwiseMax(config_.lower).cwiseMin(config_.upper);
}

void wrappedError(const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& q_ref, const std::vector<bool>& wraps,
                  Eigen::VectorXd& qe) {
  qe = q - q_ref;
  for (std::size_t i = 0; i < wraps.size() && i < static_cast<std::size_t>(qe.size()); ++i)
    if (wraps[i]) qe[i] = std::remainder(qe[i], 2.0 * M_PI);
}

Eigen::VectorXd wrappedError(const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& q_ref,
                             const std::vector<bool>& wraps) {
  Eigen::VectorXd qe;
  wrappedError(q, q_ref, wraps, qe);
  return qe;
}

Eigen::VectorXd Controller::positionError(const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& q_ref) const {
  return wrappedError(q, clampReference(q_ref), config_.wraps);
}

void Controller::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& q_ref) {
  kp_previous_ = config_.law.kp0;
  qe_previous_ = positionError(q, q_ref);
}

double Controller::consistentEnergy(double T, const Eigen::VectorXd& qe) const {
  // f(L) = T + U(L) − L, with f(T) ≥ 0 and f(T + U_max) ≤ 0 for U_max bounding U over r ∈
  // [0, 1]. The Illinois variant of regula falsi: bracketing like bisection, superlinear like
  // the secant method (≈ 6–10 evaluations to a relative 1e-14 here, against ≈ 50 bisections).
  const auto f = [&](double L) { return T + potentialEnergy(config_.law, L, qe) - L; };
  double lo = T, hi = T + 0.5 * qe.dot(kp_bound_.cwiseProduct(qe));
  double f_lo = f(lo), f_hi = f(hi);
  if (f_lo <= 0.0) return lo;  // no potential energy at all (q_e = 0)
  if (f_hi >= 0.0) return hi;
  int side = 0;
  for (int it = 0; it < 100 && hi - lo > 1e-14 * std::max(1.0, hi); ++it) {
    const double L = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double fL = f(L);
    if (fL == 0.0) return L;
    if (fL > 0.0) {
      lo = L;
      f_lo = fL;
      if (side == +1) f_hi *= 0.5;  // Illinois: halve the stale end's value
      side = +1;
    } else {
      hi = L;
      f_hi = fL;
      if (side == -1) f_lo *= 0.5;
      side = -1;
    }
  }
  return 0.5 * (lo + hi);
}

void Controller::finish(ControlUpdate& u, const Eigen::VectorXd& qd,
                        const Eigen::VectorXd& G) const {
  u.U = 0.5 * u.qe.dot(u.kp.cwiseProduct(u.qe));
  u.L = u.T + u.U;
  // Eq. 2.16 / A.1.3: τ = −K_p q_e − K_d q̇_e + G(q). The reference is a step (q̇_r = 0 between
  // steps), so q̇_e = q̇.
  u.tau_cmd = -u.kp.cwiseProduct(u.qe) - u.kd.cwiseProduct(qd) + G;
  if (config_.torque_limits)
    u.tau = u.tau_cmd.cwiseMax(-config_.effort_limit).cwiseMin(config_.effort_limit);
  else
    u.tau = u.tau_cmd;
}

void Controller::start(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       const Eigen::VectorXd& q_ref, Eigen::VectorXd& G, ControlUpdate& u) {
  clampReference(q_ref, u.q_ref);
  wrappedError(q, u.q_ref, config_.wraps, u.qe);  // positionError(q, q_ref)
  dynamics_.gravityAndKineticEnergy(q, qd, G, u.T);
  if (config_.type == ControllerType::Pd) {  // the baseline: fixed gains, nothing adapts
    u.kp = config_.law.kp0;
    u.kd = config_.law.kd0;
    finish(u, qd, G);
    u.L_ctrl = u.L;
  }
}

const ControlUpdate& Controller::tick(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                      const Eigen::VectorXd& q_ref) {
  if (!sampled()) return evaluate(q, qd, q_ref);
  // In place: every field the type of law sets is set again at every tick.
  ControlUpdate& u = ticked_;
  Eigen::VectorXd& G = G_;
  start(q, qd, q_ref, G, u);
  if (config_.type == ControllerType::Pd) return u;
  u.L_ctrl = config_.energy_feedback == EnergyFeedback::Previous
                 ? u.T + 0.5 * u.qe.dot(kp_previous_.cwiseProduct(u.qe))
                 : consistentEnergy(u.T, u.qe);
  const LawTerms law = adaptiveGains(config_.law, u.L_ctrl, u.T, u.qe, qd);
  u.r = law.r;
  u.r_T = law.r_T;
  StabilityInput in{law.kpc, kp_previous_, law.kdc, u.qe, qd, period()};
  StabilityOutcome out;
  switch (config_.stability) {
    case Stability::Thesis: out = enforceAlgorithm1(in, config_.eta); break;
    case Stability::Ros:
      // The robot code's q̇_e is the finite difference of the error over the tick (B.2 line 2).
      in.qe_dot = (u.qe - qe_previous_) / period();
      out = enforceRobotCode(in, config_.gain_rise_rate);
      break;
    case Stability::None: out = enforceNothing(in); break;
  }
  u.a = out.a;
  u.b = out.b;
  u.s = out.s;
  u.enforcement_modified = out.modified;
  u.kp = out.kp;
  u.kd = law.kdc;
  finish(u, qd, G);
  kp_previous_ = u.kp;
  qe_previous_ = u.qe;
  return u;
}

namespace {

bool sameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

const ControlUpdate& Controller::evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                          const Eigen::VectorXd& q_ref) {
  if (last_.valid && sameBits(q, last_.q) && sameBits(qd, last_.qd) && sameBits(q_ref, last_.q_ref))
    return last_.u;
  // Computed in place: once the vectors have their sizes, an evaluation allocates nothing.
  last_.valid = false;  // until it is complete (the model may throw on a non-finite state)
  ControlUpdate& u = last_.u;
  start(q, qd, q_ref, G_, u);
  if (config_.type != ControllerType::Pd) {
    u.L_ctrl = consistentEnergy(u.T, u.qe);
    adaptiveGains(config_.law, u.L_ctrl, u.T, u.qe, qd, terms_);
    u.r = terms_.r;
    u.r_T = terms_.r_T;
    u.kp = terms_.kpc;
    u.kd = terms_.kdc;
    u.a = qd.dot(u.kd.cwiseProduct(qd));
    finish(u, qd, G_);
  }
  last_.q = q, last_.qd = qd, last_.q_ref = q_ref;  // in place: the sizes stay
  last_.valid = true;
  return u;
}

}  // namespace ecpd::controller
