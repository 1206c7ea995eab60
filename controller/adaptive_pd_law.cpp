#include "controller/adaptive_pd_law.h"

#include <cmath>

namespace ecpd::controller {

double dissipation(double energy, double alpha, double beta) {
  // (eq. 3.8) r = 1 / (1 + (L/β)^α). Energies are ≥ 0; a rounding-level negative L would give
  // a NaN power for non-integer α, so it is taken as 0 (r = 1).
  const double ratio = std::max(energy, 0.0) / beta;
  return 1.0 / (1.0 + std::pow(ratio, alpha));
}

LawTerms adaptiveGains(const LawParameters& law, double L, double T, const Eigen::VectorXd& qe,
                       const Eigen::VectorXd& qd) {
  LawTerms t;
  adaptiveGains(law, L, T, qe, qd, t);
  return t;
}

void adaptiveGains(const LawParameters& law, double L, double T, const Eigen::VectorXd& qe,
                   const Eigen::VectorXd& qd, LawTerms& t) {
  const double n = static_cast<double>(qe.size());
  t.r = dissipation(L, law.alpha, law.beta);    // (3.8)
  t.r_T = dissipation(T, law.alpha, law.beta);  // (3.23)
  const double one_minus_r = 1.0 - t.r;

  // A.1.1, proportional gain
  t.p1 = (t.r * law.kp0).array() + one_minus_r * law.energy_limit / n;  // (3.11)
  t.p2 = 1.0 / (1.0 + one_minus_r * qe.array().square());               // (3.12)
  t.kpc = t.p1.cwiseProduct(t.p2);                                      // (3.9)

  // A.1.2, derivative gain
  t.d1 = t.r * law.kd0;                                    // (3.17)
  t.d2 = 1.0 / (1.0 + one_minus_r * qd.array().square());  // (3.18)
  t.d3 = (1.0 - t.r_T) * law.kd_max;                       // (3.24)
  t.kdc = t.d1.cwiseProduct(t.d2) + t.d3;                  // (3.25)
}

double potentialEnergy(const LawParameters& law, double L, const Eigen::VectorXd& qe) {
  const double r = dissipation(L, law.alpha, law.beta);  // (3.8)
  const double floor_gain = (1.0 - r) * law.energy_limit / static_cast<double>(qe.size());
  double twice_U = 0.0;
  for (Eigen::Index i = 0; i < qe.size(); ++i) {
    const double e2 = qe[i] * qe[i];
    const double kpc = (r * law.kp0[i] + floor_gain) / (1.0 + (1.0 - r) * e2);  // (3.9)–(3.12)
    twice_U += kpc * e2;
  }
  return 0.5 * twice_U;  // (3.22)
}

namespace {

// a, K̇_p, b and s of eqs. 4.13–4.16.
StabilityOutcome stabilityTerms(const StabilityInput& in) {
  StabilityOutcome out;
  out.a = in.qe_dot.dot(in.kdc.cwiseProduct(in.qe_dot));     // (4.14)
  const Eigen::VectorXd kp_dot = (in.kpc - in.kpp) / in.dt;  // (4.13)
  out.b = 0.5 * in.qe.dot(kp_dot.cwiseProduct(in.qe));       // (4.15)
  out.s = out.a / out.b;                                     // (4.16)
  out.kp = in.kpc;
  return out;
}

}  // namespace

const char* toString(Stability stability) {
  return stability == Stability::Thesis ? "thesis" : stability == Stability::Ros ? "ros" : "none";
}

StabilityOutcome enforceAlgorithm1(const StabilityInput& in, double eta) {
  StabilityOutcome out = stabilityTerms(in);
  if (out.s > 1.0) {
    out.kp = in.kpc;  // line 6
  } else if (out.s <= 1.0) {
    // Line 8, (4.17), η(s K_pc + (1 − s) K_pp), written as η(K_pp + s (K_pc − K_pp)): the same
    // blend, but K_pc − K_pp is exact where the two are close, so a huge |s| (b at rounding
    // level) multiplies the difference itself instead of leaving two products of size |s| K
    // to cancel in rounding.
    out.kp = eta * (in.kpp + out.s * (in.kpc - in.kpp));  // line 8, (4.17)
    out.modified = true;
  }
  // s NaN (a = b = 0): neither branch; K_pc stands.
  return out;
}

StabilityOutcome enforceRobotCode(const StabilityInput& in, double gain_rise_rate) {
  StabilityOutcome out = stabilityTerms(in);
  if (out.b == 0.0) {
    out.kp = in.kpp;  // B.2 lines 12–16
    out.modified = in.kpc != in.kpp;
  } else if (out.b > 0.0) {
    out.kp = in.kpp.array() + gain_rise_rate;  // B.2 lines 17–21
    out.modified = true;
  }
  return out;
}

StabilityOutcome enforceNothing(const StabilityInput& in) { return stabilityTerms(in); }

}  // namespace ecpd::controller
