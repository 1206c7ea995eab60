// The adaptive law (Appendix A), each stability enforcement variant and the controller tick,
// against values worked out by hand for a two-joint case. Each hand value is derived in the
// comment beside it from the thesis's equation, not from the code.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/adaptive_pd_law.h"
#include "controller/controller.h"

namespace ecpd::controller {
namespace {

Eigen::VectorXd v2(double a, double b) {
  Eigen::VectorXd v(2);
  v << a, b;
  return v;
}

// kp0 (10, 20), kd0 (6, 4), kd_max (20, 10), L_lim 0.8 J, α = 2, β = 0.4 J: with L = 0.4 J,
// r = 1/(1 + 1²) = ½; with T = 0.2 J, r_T = 1/(1 + ½²) = 0.8.
LawParameters handLaw() {
  LawParameters law;
  law.kp0 = v2(10, 20);
  law.kd0 = v2(6, 4);
  law.kd_max = v2(20, 10);
  law.energy_limit = 0.8;
  law.alpha = 2;
  law.beta = 0.4;
  return law;
}

TEST(Dissipation, IsOneAtRestHalfAtBetaAndFallsTowardZero) {
  EXPECT_DOUBLE_EQ(dissipation(0.0, 10, 0.6), 1.0);
  EXPECT_DOUBLE_EQ(dissipation(0.6, 10, 0.6), 0.5);
  EXPECT_NEAR(dissipation(0.8, 10, 0.6), 1.0 / (1.0 + std::pow(4.0 / 3.0, 10)), 1e-15);  // 0.0533
  EXPECT_LT(dissipation(10.0, 10, 0.6), 1e-12);
}

TEST(AdaptiveLaw, EveryTermOfAppendixA1ByHand) {
  const LawTerms t = adaptiveGains(handLaw(), 0.4, 0.2, v2(0.5, -1.0), v2(1.0, 2.0));
  EXPECT_DOUBLE_EQ(t.r, 0.5);
  EXPECT_DOUBLE_EQ(t.r_T, 0.8);
  // p1 = r K_po + (1−r) L_lim/n = (5 + 0.2, 10 + 0.2)                                 (3.11)
  EXPECT_NEAR(t.p1[0], 5.2, 1e-15);
  EXPECT_NEAR(t.p1[1], 10.2, 1e-15);
  // p2 = 1/(1 + ½ q_e²) = (1/1.125, 1/1.5)                                          (3.12)
  EXPECT_NEAR(t.p2[0], 8.0 / 9.0, 1e-15);
  EXPECT_NEAR(t.p2[1], 2.0 / 3.0, 1e-15);
  // K_pc = p1·p2 = (4.6222…, 6.8)                                                    (3.9)
  EXPECT_NEAR(t.kpc[0], 5.2 * 8.0 / 9.0, 1e-14);
  EXPECT_NEAR(t.kpc[1], 6.8, 1e-14);
  // d1 = r K_do = (3, 2); d2 = 1/(1 + ½ q̇²) = (2/3, 1/3); d3 = (1 − r_T) K_dmax = (4, 2)
  EXPECT_NEAR(t.d1[0], 3.0, 1e-15);
  EXPECT_NEAR(t.d2[1], 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(t.d3[0], 4.0, 1e-14);
  EXPECT_NEAR(t.d3[1], 2.0, 1e-14);
  // K_dc = d1·d2 + d3 = (2 + 4, 2/3 + 2)                                             (3.25)
  EXPECT_NEAR(t.kdc[0], 6.0, 1e-14);
  EXPECT_NEAR(t.kdc[1], 8.0 / 3.0, 1e-14);
}

TEST(AdaptiveLaw, PotentialEnergyIsHalfQeKpcQe) {
  const Eigen::VectorXd qe = v2(0.5, -1.0);
  const LawTerms t = adaptiveGains(handLaw(), 0.4, 0.2, qe, v2(1.0, 2.0));
  // ½ (0.25 · 4.6222 + 1 · 6.8) = 3.9778
  EXPECT_NEAR(potentialEnergy(handLaw(), 0.4, qe), 0.5 * (0.25 * 5.2 * 8.0 / 9.0 + 6.8), 1e-14);
  EXPECT_NEAR(potentialEnergy(handLaw(), 0.4, qe), 0.5 * qe.dot(t.kpc.cwiseProduct(qe)), 1e-14);
  EXPECT_GT(std::abs(potentialEnergy(handLaw(), 0.5, qe) - 3.9778), 1e-3);  // another L, another U
}

TEST(AdaptiveLaw, AtLowEnergyTheGainsAreNominalAndNearTheLimitTheyTendToLlimOverN) {
  LawParameters law = handLaw();
  law.alpha = 10;
  const LawTerms low = adaptiveGains(law, 1e-9, 1e-9, v2(0.5, -1.0), v2(1.0, 2.0));
  EXPECT_NEAR(low.kpc[1], 20.0, 1e-9);
  EXPECT_NEAR(low.kdc[0], 6.0, 1e-9);
  // r → 0: K_pc → (L_lim/n)/(1 + q_e²) (section 3.1.2), K_dc → K_dmax where T is large too.
  const LawTerms high = adaptiveGains(law, 100.0, 100.0, v2(0.5, -1.0), v2(1.0, 2.0));
  EXPECT_NEAR(high.kpc[0], 0.4 / 1.25, 1e-9);
  EXPECT_NEAR(high.kpc[1], 0.4 / 2.0, 1e-9);
  EXPECT_NEAR(high.kdc[0], 20.0, 1e-9);
}

// The stability case of the hand example: K_pp = (5, 5), dt = 1 ms, q̇_e = q̇ = (1, 2).
// a = 1·6·1 + 2·(8/3)·2 = 16.667 (4.14); K̇_p = ((4.6222 − 5), (6.8 − 5))/0.001;
// b = ½ (0.25·(−377.78) + 1·1800) = 852.78 (4.15); s = a/b = 0.019544 (4.16).
StabilityInput handStability() {
  const LawTerms t = adaptiveGains(handLaw(), 0.4, 0.2, v2(0.5, -1.0), v2(1.0, 2.0));
  return StabilityInput{t.kpc, v2(5, 5), t.kdc, v2(0.5, -1.0), v2(1.0, 2.0), 0.001};
}

TEST(Algorithm1, BlendsTowardThePreviousGainWhenTheRiseIsTooFast) {
  const StabilityOutcome out = enforceAlgorithm1(handStability(), 0.9);
  EXPECT_NEAR(out.a, 50.0 / 3.0, 1e-12);
  EXPECT_NEAR(out.b, 852.7777777777771, 1e-9);
  EXPECT_NEAR(out.s, 0.01954397394136809, 1e-12);
  EXPECT_TRUE(out.modified);
  // K' = η (s K_pc + (1 − s) K_pp), η = 0.9                                          (4.17)
  EXPECT_NEAR(out.kp[0], 4.493355048859935, 1e-12);
  EXPECT_NEAR(out.kp[1], 4.531661237785016, 1e-12);
}

TEST(Algorithm1, KeepsTheLawsGainWhenTheConditionHolds) {
  StabilityInput in = handStability();
  in.dt = 1.0;  // the same change over a second: b = 0.85278, s = 19.5 > 1
  const StabilityOutcome out = enforceAlgorithm1(in, 0.9);
  EXPECT_GT(out.s, 1.0);
  EXPECT_FALSE(out.modified);
  EXPECT_EQ(out.kp, in.kpc);
}

TEST(Algorithm1, AsWrittenRaisesTheGainWhenTheLawLowersIt) {
  // The law lowers both gains (K_pc < K_pp): b < 0, so s = a/b < 0 ≤ 1 and eq. 4.17 gives
  // K_pp + s (K_pc − K_pp) > K_pp. A finding about Algorithm 1, reproduced as written.
  StabilityInput in = handStability();
  in.kpp = v2(8, 9);
  const StabilityOutcome out = enforceAlgorithm1(in, 1.0);
  EXPECT_LT(out.b, 0.0);
  EXPECT_LT(out.s, 0.0);
  EXPECT_GT(out.kp[0], in.kpp[0]);
  EXPECT_GT(out.kp[1], in.kpp[1]);
}

// The tick of sim-elbow-adaptive-30N-algorithm1 at t = 0.148 s (issue 10's audit): r one ulp
// below 1 makes K_pc differ from K_pp by rounding, b ≈ −1e-15 and s ≈ −2e16. With η = 1 line 8
// is meant to give b' = ½ q_eᵀ (K' − K_pp)/dt q_e = a exactly (the stability condition at
// equality); as s K_pc + (1 − s) K_pp the two products of size 1e17 cancel and leave rounding.
TEST(Algorithm1, AHugeSFromARoundingLevelBStillGivesBEqualToA) {
  const double kp = 10.0, one_ulp_less = std::nextafter(kp, 0.0);
  StabilityInput in{v2(one_ulp_less, one_ulp_less),
                    v2(kp, kp),
                    v2(6.0, 6.0),
                    v2(-1e-3, 2e-3),
                    v2(0.02, -0.01),
                    0.001};
  const StabilityOutcome out = enforceAlgorithm1(in, 1.0);
  ASSERT_LT(out.s, -1e12);  // the audit's regime
  auto appliedB = [&](const Eigen::VectorXd& k) {
    return 0.5 * in.qe.dot(((k - in.kpp) / in.dt).cwiseProduct(in.qe));
  };
  EXPECT_NEAR(appliedB(out.kp), out.a, 1e-9 * out.a);
  EXPECT_LT((out.kp - in.kpp).cwiseAbs().maxCoeff(), 1e3) << out.kp.transpose();
  // The negative twin: the cancelling form of the same equation misses b' = a by far.
  const Eigen::VectorXd cancelling = out.s * in.kpc + (1.0 - out.s) * in.kpp;
  EXPECT_GT(std::abs(appliedB(cancelling) - out.a), 1e-3 * out.a);
}

TEST(Algorithm1, WithNoMotionAndNoChangeNeitherBranchApplies) {
  StabilityInput in = handStability();
  in.kpp = in.kpc;           // b = 0
  in.qe_dot = v2(0.0, 0.0);  // a = 0: s = 0/0 = NaN
  const StabilityOutcome out = enforceAlgorithm1(in, 0.5);
  EXPECT_TRUE(std::isnan(out.s));
  EXPECT_FALSE(out.modified);
  EXPECT_EQ(out.kp, in.kpc);
}

TEST(RobotCode, RisesByGainRiseRateWhateverA) {
  StabilityInput in = handStability();  // b > 0
  const StabilityOutcome out = enforceRobotCode(in, 0.01);
  EXPECT_NEAR(out.kp[0], 5.01, 1e-15);
  EXPECT_NEAR(out.kp[1], 5.01, 1e-15);
  in.qe_dot = v2(100, 100);  // a ≫ b: the condition holds, the code still limits the rise
  EXPECT_NEAR(enforceRobotCode(in, 0.01).kp[1], 5.01, 1e-15);
}

TEST(RobotCode, KeepsThePreviousGainAtBZeroAndFollowsTheLawWhenItFalls) {
  StabilityInput in = handStability();
  in.qe = v2(0.0, 0.0);  // b = 0 exactly
  EXPECT_EQ(enforceRobotCode(in, 0.01).kp, in.kpp);
  in = handStability();
  in.kpp = v2(8, 9);  // b < 0
  EXPECT_EQ(enforceRobotCode(in, 0.01).kp, in.kpc);
}

TEST(NoEnforcement, AppliesTheLawsGainAndStillReportsABS) {
  const StabilityOutcome out = enforceNothing(handStability());
  EXPECT_EQ(out.kp, handStability().kpc);
  EXPECT_NEAR(out.s, 0.01954397394136809, 1e-12);
}

// A two-joint plant with constant M = diag(2, 3) and G = (1, −2).
class ToyDynamics : public model::Dynamics {
 public:
  int dof() const override { return 2; }
  Eigen::MatrixXd massMatrix(const Eigen::VectorXd&) override {
    return v2(2, 3).asDiagonal();
  }
  Eigen::VectorXd gravity(const Eigen::VectorXd&) override { return v2(1, -2); }
  double kineticEnergy(const Eigen::VectorXd&, const Eigen::VectorXd& qd) override {
    return 0.5 * (2 * qd[0] * qd[0] + 3 * qd[1] * qd[1]);
  }
};

ControllerConfig handConfig(ControllerType type) {
  ControllerConfig c;
  c.type = type;
  c.law = handLaw();
  c.rate_hz = 1000;
  return c;
}

TEST(ControllerTick, PdBaselineIsEquation216) {
  ToyDynamics plant;
  Controller pd(handConfig(ControllerType::Pd), plant);
  pd.reset(v2(0.5, -1.0), v2(0, 0));
  const ControlUpdate u = pd.tick(v2(0.5, -1.0), v2(1.0, 2.0), v2(0, 0));
  // τ = −K_p q_e − K_d q̇ + G = (−5 − 6 + 1, 20 − 8 − 2)
  EXPECT_NEAR(u.tau[0], -10.0, 1e-14);
  EXPECT_NEAR(u.tau[1], 10.0, 1e-14);
  // T = ½(2·1 + 3·4) = 7 J; U = ½(10·0.25 + 20·1) = 11.25 J
  EXPECT_NEAR(u.T, 7.0, 1e-14);
  EXPECT_NEAR(u.U, 11.25, 1e-14);
  EXPECT_NEAR(u.L, 18.25, 1e-14);
}

TEST(ControllerTick, EffortLimitsSaturateAndTheReferenceIsClampedToTheJointLimits) {
  ToyDynamics plant;
  ControllerConfig c = handConfig(ControllerType::Pd);
  c.effort_limit = v2(3.0, 100.0);
  c.lower = v2(-1.0, -1.0);
  c.upper = v2(0.2, 1.0);
  Controller pd(c, plant);
  const ControlUpdate u = pd.tick(v2(0.5, -1.0), v2(1.0, 2.0), v2(0.7, 0));
  EXPECT_DOUBLE_EQ(u.q_ref[0], 0.2);  // 0.7 clamped to the upper limit
  EXPECT_NEAR(u.qe[0], 0.3, 1e-15);
  EXPECT_NEAR(u.tau_cmd[0], -3 - 6 + 1, 1e-14);  // −10·0.3 − 6·1 + 1 = −8
  EXPECT_DOUBLE_EQ(u.tau[0], -3.0);              // saturated
  EXPECT_NEAR(u.tau[1], 10.0, 1e-14);            // not
  c.torque_limits = false;
  EXPECT_NEAR(Controller(c, plant).tick(v2(0.5, -1.0), v2(1.0, 2.0), v2(0.7, 0)).tau[0], -8.0,
              1e-14);
}

TEST(ControllerTick, PreviousEnergyFeedbackUsesTheLastTicksGains) {
  ToyDynamics plant;
  ControllerConfig c = handConfig(ControllerType::Adaptive);
  c.stability = Stability::None;
  Controller law(c, plant);
  const Eigen::VectorXd q = v2(0.1, -0.05), qd = v2(0.2, 0.1);
  law.reset(q, v2(0, 0));
  const ControlUpdate first = law.tick(q, qd, v2(0, 0));
  // First tick: K_pp = K_po, so L_ctrl = T + ½(10·0.01 + 20·0.0025) = 0.055 + 0.075
  EXPECT_NEAR(first.L_ctrl, 0.5 * (2 * 0.04 + 3 * 0.01) + 0.5 * (10 * 0.01 + 20 * 0.0025), 1e-15);
  const ControlUpdate second = law.tick(q, qd, v2(0, 0));
  EXPECT_NEAR(second.L_ctrl, second.T + 0.5 * q.dot(first.kp.cwiseProduct(q)), 1e-15);
  EXPECT_NE(second.L_ctrl, first.L_ctrl);  // negative twin: it did change
}

TEST(ControllerTick, ConsistentEnergyFeedbackSolvesTheAlgebraicLoop) {
  ToyDynamics plant;
  ControllerConfig c = handConfig(ControllerType::Adaptive);
  c.stability = Stability::None;
  c.energy_feedback = EnergyFeedback::Consistent;
  Controller law(c, plant);
  const Eigen::VectorXd q = v2(0.3, -0.2), qd = v2(0.3, 0.1);
  const ControlUpdate u = law.tick(q, qd, v2(0, 0));
  // Fixed point: L = T + ½ q_eᵀ K_pc(L) q_e, and with no enforcement L_ctrl = L.
  const LawTerms t = adaptiveGains(c.law, u.L_ctrl, u.T, q, qd);
  EXPECT_NEAR(u.L_ctrl, u.T + 0.5 * q.dot(t.kpc.cwiseProduct(q)), 1e-12);
  EXPECT_NEAR(u.L, u.L_ctrl, 1e-12);
  // Negative twin: the previous-gains energy of the same state is not the fixed point.
  c.energy_feedback = EnergyFeedback::Previous;
  Controller previous(c, plant);
  previous.reset(q, v2(0, 0));
  const ControlUpdate p = previous.tick(q, qd, v2(0, 0));
  EXPECT_GT(std::abs(p.L_ctrl - p.L), 1e-3);
}

TEST(ControllerTick, RosVariantUsesTheFiniteDifferenceOfTheError) {
  ToyDynamics plant;
  ControllerConfig c = handConfig(ControllerType::Adaptive);
  c.stability = Stability::Ros;
  Controller law(c, plant);
  law.reset(v2(0.1, 0.0), v2(0, 0));
  // The error moved by (0.001, 0.002) over the 1 ms tick: q̇_e = (1, 2) whatever q̇ says.
  const ControlUpdate u = law.tick(v2(0.101, 0.002), v2(0, 0), v2(0, 0));
  const double a = 1.0 * u.kd[0] * 1.0 + 2.0 * u.kd[1] * 2.0;
  EXPECT_NEAR(u.a, a, 1e-9 * a);
  // With q̇ = 0 in the law, a would be 0 for the thesis variant: the two differ.
  c.stability = Stability::Thesis;
  Controller thesis(c, plant);
  thesis.reset(v2(0.1, 0.0), v2(0, 0));
  EXPECT_EQ(thesis.tick(v2(0.101, 0.002), v2(0, 0), v2(0, 0)).a, 0.0);
}

TEST(ControllerTick, ContinuousJointsTakeTheShortestAngle) {
  ToyDynamics plant;
  ControllerConfig c = handConfig(ControllerType::Pd);
  c.wraps = {true, false};
  Controller pd(c, plant);
  const Eigen::VectorXd qe = pd.positionError(v2(3.0, 3.0), v2(-3.0, -3.0));
  EXPECT_NEAR(qe[0], 6.0 - 2 * M_PI, 1e-15);
  EXPECT_NEAR(qe[1], 6.0, 1e-15);
}

// evaluate() remembers its last state: asked again about the same state (bit for bit) it gives
// what a fresh controller computes there, and any other state, even one ulp away, is computed
// afresh.
TEST(ContinuousLaw, TheSameStateGivesTheSameAnswerAndAnotherOneIsComputedAfresh) {
  ToyDynamics plant;
  ControllerConfig c = handConfig(ControllerType::Adaptive);
  c.rate_hz = 0.0;
  const Eigen::VectorXd q = v2(0.3, -0.2), qd = v2(0.3, 0.1), q_ref = v2(0, 0);
  Eigen::VectorXd qd_ulp = qd;
  qd_ulp[0] = std::nextafter(qd[0], 1.0);
  const auto same = [](const ControlUpdate& a, const ControlUpdate& b) {
    return a.tau == b.tau && a.tau_cmd == b.tau_cmd && a.kp == b.kp && a.kd == b.kd &&
           a.L_ctrl == b.L_ctrl && a.L == b.L && a.U == b.U && a.r == b.r && a.r_T == b.r_T &&
           a.a == b.a;
  };
  const auto fresh = [&](const Eigen::VectorXd& qd_at) {
    return Controller(c, plant).evaluate(q, qd_at, q_ref);
  };
  Controller law(c, plant);
  const ControlUpdate first = law.evaluate(q, qd, q_ref);
  EXPECT_TRUE(same(first, fresh(qd)));
  EXPECT_TRUE(same(law.evaluate(q, qd, q_ref), first));  // asked again
  // The twin: one ulp of q̇ away is another answer (checked against a fresh controller, whose
  // answer does differ from the first one's), and then the first state again.
  const ControlUpdate ulp = law.evaluate(q, qd_ulp, q_ref);
  ASSERT_FALSE(same(fresh(qd_ulp), first));
  EXPECT_TRUE(same(ulp, fresh(qd_ulp)));
  EXPECT_TRUE(same(law.evaluate(q, qd, q_ref), first));
  EXPECT_FALSE(same(law.evaluate(q, qd, v2(0.1, 0)), first));  // another reference
}

}  // namespace
}  // namespace ecpd::controller
