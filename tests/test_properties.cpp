// Each verified property on runs built to pass it and on runs (or inputs) built to break it.
#include <gtest/gtest.h>

#include <functional>

#include "model/urdf_chain.h"
#include "verification/properties.h"

namespace ecpd::verification {
namespace {

std::string bundled(const std::string& f) { return std::string(ECPD_SOURCE_DIR) + "/" + f; }

simulation::Scenario scenario(const std::string& file, const std::vector<std::string>& o = {}) {
  return simulation::loadScenario(bundled("scenarios/" + file), o);
}

TEST(EnergyBound, HoldsForTheAdaptiveLawAndFailsForThePdBaseline) {
  const simulation::Scenario held =
      scenario("sim-elbow-adaptive-15N.yaml",
               {"controller.rate_hz=0", "controller.torque_limits=none", "duration=4"});
  const PropertyResult ok = energyBound(held, simulation::runScenario(held));
  EXPECT_TRUE(ok.pass) << ok.detail;
  EXPECT_LT(ok.value, ok.limit);
  const simulation::Scenario pd = scenario(
      "sim-pd-30N.yaml", {"controller.rate_hz=0", "controller.torque_limits=none", "duration=3"});
  const PropertyResult broken = energyBound(pd, simulation::runScenario(pd));
  EXPECT_FALSE(broken.pass) << broken.detail;
  EXPECT_GT(broken.value, broken.limit);
  EXPECT_NE(broken.detail.find("first crossing"), std::string::npos);
}

// Two ticks by hand: K_p rises from 10 to 10 + ΔK on one joint with q_e = 0.1 rad, dt = 1 ms:
// b = ½ · 0.01 · ΔK / 0.001 = 5 ΔK W, against a.
simulation::RunResult twoTicks(double dK, double a) {
  simulation::RunResult run;
  for (int k = 0; k < 2; ++k) {
    simulation::TraceRow row;
    row.t = k * 0.001;
    row.q = Eigen::VectorXd::Constant(1, 0.1);
    row.qd = Eigen::VectorXd::Zero(1);
    row.q_ref = Eigen::VectorXd::Zero(1);
    row.kp = Eigen::VectorXd::Constant(1, 10.0 + k * dK);
    row.kd = Eigen::VectorXd::Constant(1, 1.0);
    row.a = a;
    run.trace.push_back(row);
  }
  return run;
}

TEST(StabilityCondition, FlagsATickWhoseGainRisesFasterThanTheDampingAllows) {
  simulation::Scenario sc;
  sc.name = "hand";
  sc.controller.rate_hz = 1000;
  EXPECT_TRUE(stabilityCondition(sc, twoTicks(0.1, 0.6)).pass);              // b = 0.5 < a = 0.6
  const PropertyResult broken = stabilityCondition(sc, twoTicks(0.2, 0.6));  // b = 1.0 > a
  EXPECT_FALSE(broken.pass);
  EXPECT_EQ(broken.value, 1.0);
  EXPECT_NE(broken.detail.find("largest b − a 0.4"), std::string::npos) << broken.detail;
  EXPECT_TRUE(stabilityCondition(sc, twoTicks(-5.0, 0.0)).pass);  // falling gains never violate
}

// The evidence says which a the ticks were held to: the robot code's finite-difference one for
// `ros`, eq. 4.14's q̇ᵀK_d q̇ otherwise; a ros run also counts the ticks against eq. 4.14's a
// (here q̇ = 0, so a = 0 < b: the tick that passes against a = 0.6 breaks it).
TEST(StabilityCondition, ItsEvidenceNamesTheDampingTermItUsed) {
  simulation::Scenario sc;
  sc.name = "hand";
  sc.controller.rate_hz = 1000;
  sc.controller.stability = controller::Stability::Ros;
  const PropertyResult ros = stabilityCondition(sc, twoTicks(0.1, 0.6));
  EXPECT_TRUE(ros.pass) << ros.detail;
  EXPECT_NE(ros.detail.find("finite difference"), std::string::npos) << ros.detail;
  EXPECT_NE(ros.detail.find("against eq. 4.14's q̇ᵀK_d q̇ instead: 1 ticks"), std::string::npos)
      << ros.detail;
  sc.controller.stability = controller::Stability::Thesis;
  const PropertyResult thesis = stabilityCondition(sc, twoTicks(0.1, 0.6));
  EXPECT_NE(thesis.detail.find("q̇ᵀK_d q̇ of eq. 4.14"), std::string::npos) << thesis.detail;
  EXPECT_EQ(thesis.detail.find("finite difference"), std::string::npos) << thesis.detail;
  EXPECT_EQ(thesis.detail.find("instead"), std::string::npos) << thesis.detail;
}

// A continuous joint just either side of ±π: q = π − 0.05, q_ref = −π + 0.05. The controller's
// error is the short way round, −0.1 rad, so b = 5 ΔK W as in twoTicks; q − q_ref unwrapped
// (2π − 0.1 rad) would make b about 3800 times that. Negative twin: the same numbers on a
// joint that does not wrap (a revolute joint cannot be there, but the property must not care).
TEST(StabilityCondition, AContinuousJointsErrorWrapsAsTheControllersDoes) {
  simulation::Scenario sc;
  sc.name = "hand";
  sc.controller.rate_hz = 1000;
  simulation::RunResult run = twoTicks(0.1, 0.6);  // b = 0.5 W < a = 0.6 W when wrapped
  for (auto row : run.trace) {
    row.q[0] = M_PI - 0.05;
    row.q_ref[0] = -M_PI + 0.05;
  }
  sc.wraps = {true};
  EXPECT_NEAR(positionError(sc, run.trace[1])[0], -0.1, 1e-12);
  const PropertyResult wrapped = stabilityCondition(sc, run);
  EXPECT_TRUE(wrapped.pass) << wrapped.detail;
  EXPECT_NEAR(appliedB(sc, run.trace[1], run.trace[0], 1e-3), 0.5, 1e-9);
  sc.wraps = {false};
  const PropertyResult unwrapped = stabilityCondition(sc, run);
  EXPECT_FALSE(unwrapped.pass) << unwrapped.detail;
  EXPECT_GT(appliedB(sc, run.trace[1], run.trace[0], 1e-3), 1000.0);
}

TEST(StabilityCondition, Algorithm1HoldsItWhereNoEnforcementDoesNot) {
  // kd0 = 1 keeps the 1 kHz loop stable (kd·dt·λmax(M⁻¹) ≈ 0.5); kd_max = 3 lets the push
  // drive the gains through their rise.
  const std::vector<std::string> o{"duration=2.5", "controller.torque_limits=none",
                                   "controller.kd0=1", "controller.kd_max=3",
                                   "integrator.method=rk4"};
  auto with = [&](const std::string& stability) {
    auto oo = o;
    oo.push_back("controller.stability=" + stability);
    const simulation::Scenario sc = scenario("sim-elbow-adaptive-30N.yaml", oo);
    return stabilityCondition(sc, simulation::runScenario(sc));
  };
  const PropertyResult thesis = with("thesis");
  EXPECT_TRUE(thesis.pass) << thesis.detail;
  const PropertyResult none = with("none");
  EXPECT_FALSE(none.pass) << none.detail;
  EXPECT_GT(none.value, 0.0);
}

TEST(GainPositivity, ReportsTheSmallestGainAndFailsAtZero) {
  simulation::Scenario sc;
  sc.name = "hand";
  simulation::RunResult run = twoTicks(0.0, 0.0);
  EXPECT_TRUE(gainPositivity(sc, run).pass);
  EXPECT_DOUBLE_EQ(gainPositivity(sc, run).value, 10.0);
  run.trace[1].kp[0] = 0.0;
  EXPECT_FALSE(gainPositivity(sc, run).pass);
  run.trace[1].kp[0] = 1.0;
  run.trace[1].kd[0] = -0.1;
  EXPECT_FALSE(gainPositivity(sc, run).pass);
}

TEST(Convergence, PassesWhenTheJointSettlesAndFailsWhenItNeverDoes) {
  const simulation::Scenario settles = scenario(
      "sim-elbow-adaptive-15N.yaml", {"controller.rate_hz=0", "controller.torque_limits=none"});
  const PropertyResult ok = convergence(settles, simulation::runScenario(settles));
  EXPECT_TRUE(ok.pass) << ok.detail;
  EXPECT_GT(ok.value, 0.5);
  // As written, the effort-limit sag keeps arm_right_2_joint outside its 2 % band for good.
  const simulation::Scenario sags = scenario("sim-elbow-pd-15N.yaml", {"duration=4"});
  const PropertyResult broken = convergence(sags, simulation::runScenario(sags));
  EXPECT_FALSE(broken.pass) << broken.detail;
}

TEST(StructuralChecks, HoldOnTalosAndFailForAWrongC) {
  const simulation::Scenario sc = scenario("sim-elbow-adaptive-30N.yaml", {"duration=1.5"});
  const simulation::RunResult run = simulation::runScenario(sc);
  const model::RobotModel robot_model(model::loadUrdfChain(sc.urdf, {}));
  model::RobotWorkspace robot(robot_model);
  const StructuralChecks ok = structuralChecks(sc, run, robot, 50, 40);
  EXPECT_TRUE(ok.skew_symmetry.pass) << ok.skew_symmetry.detail;
  EXPECT_TRUE(ok.coriolis_consistency.pass) << ok.coriolis_consistency.detail;
  EXPECT_TRUE(ok.mass_matrix_pd.pass) << ok.mass_matrix_pd.detail;
  // Negative twin: C without the ½ of the Christoffel symbols.
  const StructuralChecks broken = structuralChecks(
      sc, run, robot, 50, 40,
      [&robot](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) -> Eigen::MatrixXd {
        return 2.0 * robot.coriolisMatrix(q, qd);
      });
  EXPECT_FALSE(broken.skew_symmetry.pass);
  EXPECT_FALSE(broken.coriolis_consistency.pass);
}

TEST(LyapunovIdentity, TheBudgetClosesTheProofsFormulaOnARealRun) {
  // A push, effort limits, friction and a 5 % heavier plant: every term of the budget is at work.
  const simulation::Scenario sc =
      scenario("sim-elbow-adaptive-30N.yaml",
               {"duration=2.0", "controller.kd0=1", "model.joint_friction=urdf",
                "model.mass_scale=1.05", "integrator.method=cvode-adams"});
  const simulation::RunResult run = simulation::runScenario(sc);
  const PropertyResult p = lyapunovIdentity(sc, run);
  EXPECT_TRUE(p.pass) << p.detail;
  for (const char* term : {"external", "friction", "gravity_model", "sampling", "damping"})
    EXPECT_NE(p.detail.find(term), std::string::npos) << term;
  // Negative twins: drop one term of the budget (as a proof that ignores the push would), or
  // corrupt one tick's measured change, and the identity no longer closes.
  simulation::RunResult no_external = run;
  for (auto row : no_external.trace) row.budget[simulation::kExternal] = 0.0;
  EXPECT_FALSE(lyapunovIdentity(sc, no_external).pass);
  simulation::RunResult corrupted = run;
  corrupted.trace[1500].dV_flow += 1e-3;
  EXPECT_FALSE(lyapunovIdentity(sc, corrupted).pass);
}

// Simbody's integrators carry (q, u) only. A sampled run with them once read the budget's
// quadratures past the end of Simbody's state (a segfault, or garbage budgets); now the run
// integrates no budget and lyapunov_identity says it was not evaluated.
TEST(LyapunovIdentity, IsNotEvaluatedWhereTheIntegratorCarriesNoBudget) {
  const simulation::Scenario sc =
      scenario("sim-elbow-adaptive-30N.yaml", {"duration=0.3", "integrator.method=simbody-rkm",
                                               "integrator.rtol=1e-6", "integrator.atol=1e-8"});
  const simulation::RunResult run = simulation::runScenario(sc);
  ASSERT_TRUE(run.summary.failure.empty()) << run.summary.failure;
  EXPECT_FALSE(run.budgeted);
  const PropertyResult p = lyapunovIdentity(sc, run);
  EXPECT_NE(p.detail.find("not evaluated"), std::string::npos) << p.detail;
  // Twin: the same run with a SUNDIALS method integrates the budget and evaluates the identity.
  const simulation::Scenario bdf = scenario("sim-elbow-adaptive-30N.yaml", {"duration=0.3"});
  const simulation::RunResult with_budget = simulation::runScenario(bdf);
  EXPECT_TRUE(with_budget.budgeted);
  EXPECT_EQ(lyapunovIdentity(bdf, with_budget).detail.find("not evaluated"), std::string::npos);
}

// One term of a trace row (J), to sum over a run or to take out of it.
using Term = std::function<double&(simulation::MutableTraceView&)>;

double total(simulation::RunResult run, const Term& term) {
  double sum = 0.0;
  for (auto row : run.trace) sum += term(row);
  return sum;
}

// lyapunov_identity on the run with `term` set to 0 in every row: the negative twin of a run
// whose identity closes only with that term.
PropertyResult lyapunovIdentityWithout(const simulation::Scenario& sc, simulation::RunResult run,
                                       const Term& term) {
  for (auto row : run.trace) term(row) = 0.0;
  return lyapunovIdentity(sc, run);
}

const Term kReferenceJump = [](simulation::MutableTraceView& row) -> double& {
  return row.dV_reference;
};
const Term kGainRate = [](simulation::MutableTraceView& row) -> double& {
  return row.budget[simulation::kGainRate];
};

// A reference step moves q_e, and V with it, while q, q̇ and the held gains stay: a jump the
// budget's powers cannot account for. On a tick boundary it belongs to the next tick (as the
// gain change does); strictly inside a tick it is the tick's dV_reference.
TEST(LyapunovIdentity, AccountsForReferenceStepsOnAndBetweenTicks) {
  for (const char* at : {"1.0", "1.0004"}) {
    const simulation::Scenario sc =
        scenario("sim-adaptive-reference-step.yaml",
                 {"duration=1.3", std::string("reference.steps.0.t=") + at});
    const simulation::RunResult run = simulation::runScenario(sc);
    const PropertyResult p = lyapunovIdentity(sc, run);
    EXPECT_TRUE(p.pass) << at << ": " << p.detail;
    const double jumps = total(run, kReferenceJump);
    if (std::string(at) == "1.0") {
      EXPECT_EQ(jumps, 0.0);
      // No crossing is invented at the step: the energy the tick ends with is against the
      // reference it held (the peak stays under the limit).
      EXPECT_LT(run.summary.peak_energy_J, sc.controller.law.energy_limit);
      EXPECT_EQ(run.summary.time_over_limit_s, 0.0);
    } else {
      EXPECT_GT(std::abs(jumps), 1e-3);
      // Negative twin: without the jump the identity no longer closes on that tick.
      EXPECT_FALSE(lyapunovIdentityWithout(sc, run, kReferenceJump).pass);
    }
  }
}

// The proof's own case: the continuous-time law, no effort limits. V's change over every 1 ms
// is −q̇ᵀK_d q̇ + ½q_eᵀK̇_p q_e (eq. 4.10) plus the push's and the stops' work, to integration
// accuracy. Negative twin: without the gains' motion (the ½q_eᵀK̇_p q_e term a proof with fixed
// gains would have), the identity does not close.
TEST(LyapunovIdentity, ClosesForTheContinuousTimeLawWithTheGainsMotion) {
  const simulation::Scenario sc = scenario("ideal-elbow-adaptive-30N.yaml", {"duration=3.5"});
  const simulation::RunResult run = simulation::runScenario(sc);
  ASSERT_TRUE(run.budgeted);
  const PropertyResult p = lyapunovIdentity(sc, run);
  EXPECT_TRUE(p.pass) << p.detail;
  EXPECT_GT(std::abs(total(run, kGainRate)), 1e-2) << "the gains move";
  EXPECT_FALSE(lyapunovIdentityWithout(sc, run, kGainRate).pass);
  // And a run without the budget says so instead of passing.
  const PropertyResult none = lyapunovIdentity(sc, simulation::runScenario(sc, {}, false));
  EXPECT_NE(none.detail.find("not evaluated"), std::string::npos) << none.detail;
}

}  // namespace
}  // namespace ecpd::verification
