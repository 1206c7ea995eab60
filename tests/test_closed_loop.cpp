// The closed loop end to end: integrators agree with each other on a thesis scenario; a free
// arm under exact gravity compensation conserves its kinetic energy; the tick structure and
// the energy crossings behave as CONTRACT.md says.
#include <gtest/gtest.h>

#include <cmath>

#include "common/paths.h"
#include "simulation/closed_loop.h"
#include "simulation/scenario.h"

namespace ecpd::simulation {
namespace {

std::string bundled(const std::string& f) { return std::string(ECPD_SOURCE_DIR) + "/" + f; }

double maxJointDifference(const RunResult& a, const RunResult& b) {
  double worst = 0.0;
  EXPECT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < std::min(a.trace.size(), b.trace.size()); ++i)
    worst = std::max(worst, (a.trace[i].q - b.trace[i].q).cwiseAbs().maxCoeff());
  return worst;
}

// On the continuous-time law: at 1 kHz the thesis gains put arm_right_5_joint beyond the
// zero-order-hold stability bound (kd·dt·λmax(M⁻¹) ≈ 3.2 > 2), and the resulting saturated
// chatter amplifies differences of 1e-10 between methods into centiradians (measured: 0.017
// rad between cvode-bdf and cvode-adams over 2 s), which says nothing about the integrators.
TEST(ClosedLoop, ErrorControlledMethodsAgreeOnTheThesis30NScenario) {
  const std::vector<std::string> common{"duration=2.0", "integrator.rtol=1e-10",
                                        "integrator.atol=1e-12", "controller.rate_hz=0"};
  auto run = [&](const std::string& method) {
    auto o = common;
    o.push_back("integrator.method=" + method);
    return runScenario(loadScenario(bundled("scenarios/sim-elbow-adaptive-30N.yaml"), o));
  };
  const RunResult bdf = run("cvode-bdf");
  ASSERT_TRUE(bdf.summary.failure.empty()) << bdf.summary.failure;
  for (const std::string m : {"cvode-adams", "arkode-erk", "simbody-rkm", "simbody-cpodes"}) {
    const RunResult other = run(m);
    ASSERT_TRUE(other.summary.failure.empty()) << other.summary.failure;
    EXPECT_LT(maxJointDifference(bdf, other), 1e-6) << m;
  }
  // Negative twin: a loose tolerance does not reproduce the tight run to 1e-6 rad.
  auto loose = common;
  loose[1] = "integrator.rtol=1e-3";
  loose[2] = "integrator.atol=1e-3";
  loose.push_back("integrator.method=cvode-bdf");  // measured: 4.5e-4 rad off
  EXPECT_GT(maxJointDifference(bdf, runScenario(loadScenario(
                                        bundled("scenarios/sim-elbow-adaptive-30N.yaml"), loose))),
            1e-6);
}

// Kinetic energy of a free arm (τ = G(q) exactly, no friction, no stops): constant.
const char* kFreeArm = R"(
name: free-arm
controller: {type: pd, kp0: 0, kd0: 0, rate_hz: 0, torque_limits: none}
model: {joint_stops: none, joint_friction: none}
initial: {q: [0.3, -0.8, 0.2, -1.0, 0.4, 0.1, 0.2], qd: [0.4, -0.3, 0.5, 0.2, -0.6, 0.3, 0.2]}
duration: 5.0
integrator: {method: cvode-bdf, rtol: 1.0e-11, atol: 1.0e-13}
)";

double relativeKineticEnergyDrift(const RunResult& run) {
  const double T0 = run.trace.front().T;
  double worst = 0.0;
  for (const auto& row : run.trace) worst = std::max(worst, std::abs(row.T - T0) / T0);
  return worst;
}

TEST(ClosedLoop, ExactGravityCompensationConservesKineticEnergy) {
  const RunResult run = runScenario(parseScenario(kFreeArm, "free-arm.yaml"));
  ASSERT_TRUE(run.summary.failure.empty()) << run.summary.failure;
  ASSERT_GT(run.trace.front().T, 0.01);
  EXPECT_LT(relativeKineticEnergyDrift(run), 1e-8);
  // Negative twin: the same compensation sampled at 1 kHz (held over each tick) is not exact.
  const RunResult sampled =
      runScenario(parseScenario(kFreeArm, "free-arm.yaml", {"controller.rate_hz=1000"}));
  EXPECT_GT(relativeKineticEnergyDrift(sampled), 1e-6);
}

TEST(ClosedLoop, OneRowPerTickAndTheTorqueIsHeldOverTheTick) {
  const RunResult run =
      runScenario(loadScenario(bundled("scenarios/sim-elbow-pd-15N.yaml"), {"duration=0.05"}));
  ASSERT_EQ(run.trace.size(), 51u);  // t = 0, 1, ..., 50 ms
  EXPECT_DOUBLE_EQ(run.trace[10].t, 0.010);
  EXPECT_GE(run.summary.integrator.restarts, 50);
}

TEST(ClosedLoop, EnergyCrossingsOfThePdBaselineAreLocated) {
  // PD at 30 N at the link-5 point: the thesis reports it crossing 0.8 J.
  const RunResult run =
      runScenario(loadScenario(bundled("scenarios/sim-pd-30N.yaml"), {"duration=3.0"}));
  ASSERT_TRUE(run.summary.failure.empty()) << run.summary.failure;
  ASSERT_TRUE(run.summary.first_limit_crossing_s.has_value());
  const double tc = *run.summary.first_limit_crossing_s;
  EXPECT_GT(tc, 1.0);  // after the push began
  // Between the rows around the crossing, L goes from below to above the limit.
  const auto& rows = run.trace;
  const std::size_t k = static_cast<std::size_t>(std::floor(tc * 1000.0));
  EXPECT_LE(rows[k].L, 0.8 + 1e-9);
  EXPECT_GE(rows[k + 1].L, 0.8 - 1e-9);
  EXPECT_GT(run.summary.time_over_limit_s, 0.0);
}

// The tuner's runs skip the event function (its measures use the rows alone): the motion and
// every row are the same bit for bit, and the summary says the crossings are not known instead
// of giving a time over the limit from the ticks alone. The twin is the located run itself,
// which crosses the limit. On the continuous-time law, where the root check costs a law
// evaluation at every step.
TEST(ClosedLoop, WithoutLocatedCrossingsTheRowsAreTheSameAndTheTimeOverTheLimitIsUnknown) {
  const Scenario sc = loadScenario(bundled("scenarios/ideal-elbow-pd-30N.yaml"), {"duration=2.0"});
  const RunResult located = runScenario(sc, {}, false),
                  unlocated = runScenario(sc, {}, false, false);
  ASSERT_TRUE(located.summary.failure.empty() && unlocated.summary.failure.empty());
  ASSERT_EQ(located.trace.size(), unlocated.trace.size());
  for (std::size_t i = 0; i < located.trace.size(); ++i) {
    ASSERT_EQ(located.trace[i].q, unlocated.trace[i].q) << "row " << i;
    ASSERT_EQ(located.trace[i].L, unlocated.trace[i].L) << "row " << i;
  }
  EXPECT_EQ(located.summary.integrator.steps, unlocated.summary.integrator.steps);
  EXPECT_FALSE(std::isnan(located.summary.time_over_limit_s));
  EXPECT_FALSE(located.summary.limit_crossings_s.empty());
  EXPECT_GT(located.summary.time_over_limit_s, 0.0);
  EXPECT_TRUE(unlocated.summary.limit_crossings_s.empty());
  EXPECT_TRUE(std::isnan(unlocated.summary.time_over_limit_s));
  EXPECT_FALSE(unlocated.summary.first_limit_crossing_s.has_value());
  EXPECT_EQ(located.summary.integrator.rhs_evaluations,
            unlocated.summary.integrator.rhs_evaluations);
}

}  // namespace
}  // namespace ecpd::simulation

namespace ecpd::simulation {
namespace {

// A still arm under PD with gravity compensation from the nominal model.
const char* kHold = R"(
name: hold
controller: {type: pd, kp0: 10, kd0: 1, torque_limits: none}
initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
duration: 3.0
integrator: {method: cvode-bdf, rtol: 1.0e-9, atol: 1.0e-11}
)";

TEST(ClosedLoop, MassMismatchShowsAsAGravityModelError) {
  const RunResult exact = runScenario(parseScenario(kHold, "hold.yaml", {"controller.rate_hz=0"}));
  EXPECT_LT(exact.summary.max_abs_error_rad.maxCoeff(), 1e-6);  // nothing to correct
  // A plant 10 % heavier than the controller's model sags until K_p q_e makes up 0.1 G(q).
  const RunResult heavy = runScenario(
      parseScenario(kHold, "hold.yaml", {"controller.rate_hz=0", "model.mass_scale=1.1"}));
  EXPECT_GT(heavy.summary.max_abs_error_rad[1], 0.1);
}

TEST(ClosedLoop, JointStopsHoldTheLimitAndKeepTheirEnergyApart) {
  // 150 N at the elbow drives arm_right_2_joint (upper limit 0) from −1 rad to 0.54 rad
  // without stops (measured); the stop holds it to 0.066 rad, against a 40 N·m push.
  const std::vector<std::string> o{"duration=2.5", "controller.rate_hz=0",
                                   "controller.torque_limits=none", "disturbances.0.magnitude=150"};
  const RunResult with = runScenario(loadScenario(bundled("scenarios/sim-elbow-pd-30N.yaml"), o));
  double q2_max = -10.0;
  for (const auto& row : with.trace) q2_max = std::max(q2_max, row.q[1]);
  EXPECT_GT(q2_max, 0.0);  // it reaches the stop...
  EXPECT_LT(q2_max, 0.1);  // ...which holds it within a few centiradians
  EXPECT_GT(with.summary.peak_stop_energy_J, 0.0);
  auto without_stops = o;
  without_stops.push_back("model.joint_stops=none");
  const RunResult without =
      runScenario(loadScenario(bundled("scenarios/sim-elbow-pd-30N.yaml"), without_stops));
  double q2_free = -10.0;
  for (const auto& row : without.trace) q2_free = std::max(q2_free, row.q[1]);
  EXPECT_GT(q2_free, 0.2);  // negative twin: nothing stops the joint
  EXPECT_EQ(without.summary.peak_stop_energy_J, 0.0);
}

TEST(ClosedLoop, UrdfFrictionDissipatesTheFreeArmsEnergy) {
  const RunResult free = runScenario(parseScenario(kFreeArm, "free-arm.yaml", {"duration=1.0"}));
  const RunResult damped = runScenario(
      parseScenario(kFreeArm, "free-arm.yaml", {"duration=1.0", "model.joint_friction=urdf"}));
  EXPECT_NEAR(free.trace.back().T, free.trace.front().T, 1e-6 * free.trace.front().T);
  EXPECT_LT(damped.trace.back().T, 0.5 * damped.trace.front().T);
}

}  // namespace
}  // namespace ecpd::simulation

namespace ecpd::simulation {
namespace {

// With the URDF friction on a sampled law, cvode-bdf's Newton iteration takes the closed loop's
// analytic Jacobian of the friction and the stops (closed_loop.cpp): it follows arkode-erk on
// the hardware-like PD run, with no difference-quotient evaluations (2n + 8 = 22 per Jacobian,
// one at least after every tick's restart). The twin: without the friction CVODE builds its
// Jacobian by difference quotients again, and the evaluations per step show it.
TEST(ClosedLoop, BdfUsesTheFrictionJacobianAndAgreesWithTheExplicitMethod) {
  auto run = [](const std::string& method, const std::string& friction) {
    return runScenario(loadScenario(
        bundled("scenarios/hw-pd-gradual.yaml"),
        {"duration=0.5", "integrator.method=" + method, "model.joint_friction=" + friction}));
  };
  const auto perStep = [](const RunResult& r) {
    return static_cast<double>(r.summary.integrator.rhs_evaluations) / r.summary.integrator.steps;
  };
  const RunResult erk = run("arkode-erk", "urdf"), bdf = run("cvode-bdf", "urdf");
  ASSERT_TRUE(erk.summary.failure.empty()) << erk.summary.failure;
  ASSERT_TRUE(bdf.summary.failure.empty()) << bdf.summary.failure;
  EXPECT_LT(maxJointDifference(erk, bdf), 1e-6);
  EXPECT_LT(perStep(bdf), 5.0);  // Newton iterations and a restart per tick: 2.4 measured
  const RunResult bdf_free = run("cvode-bdf", "none");
  ASSERT_TRUE(bdf_free.summary.failure.empty()) << bdf_free.summary.failure;
  EXPECT_GT(perStep(bdf_free), 5.0);  // the difference quotients come back: 12.7 measured
}

TEST(ClosedLoop, AReferenceStepMovesTheReferenceAndTheArmFollows) {
  const RunResult run = runScenario(
      parseScenario(kHold, "hold.yaml",
                    {"controller.rate_hz=0",
                     "reference.steps=[{t: 0.5, q: [0.2, -0.6, 0.3, -1.0, 0.2, 0.1, 0.0]}]"}));
  ASSERT_TRUE(run.summary.failure.empty()) << run.summary.failure;
  EXPECT_DOUBLE_EQ(run.trace[499].q_ref[1], -0.8);
  EXPECT_DOUBLE_EQ(run.trace[500].q_ref[1], -0.6);
  EXPECT_NEAR(run.trace.back().q[1], -0.6,
              0.05);  // near the new reference (kd0 = 1: still ringing)
  EXPECT_GT(run.trace.back().q[1] - run.trace[499].q[1], 0.15);
}

TEST(ClosedLoop, AWorldDirectionForceDoesWorkAlongItsDirection) {
  // Pushing the elbow straight down (gravity's way) against PD: positive external power while
  // the arm gives way, and the reverse push the other way round.
  auto power = [](double sign) {
    const std::string f = std::to_string(sign * 20.0);
    const RunResult run = runScenario(parseScenario(
        kHold, "hold.yaml",
        {"controller.rate_hz=0", "duration=1.0",
         "disturbances=[{type: force, link: arm_right_4_link, direction: [0, 0, -1], magnitude: " +
             f + ", start: 0.2, end: 0.6}]"}));
    double work = 0.0;
    for (const auto& row : run.trace) work += row.P_ext * 1e-3;
    return work;
  };
  EXPECT_GT(power(+1.0), 1e-3);
  EXPECT_GT(power(-1.0), 1e-3);  // either way, the push does work on an arm that yields to it
  // Negative twin: no push, no work.
  const RunResult still =
      runScenario(parseScenario(kHold, "hold.yaml", {"controller.rate_hz=0", "duration=0.5"}));
  for (const auto& row : still.trace) EXPECT_EQ(row.P_ext, 0.0);
}

}  // namespace
}  // namespace ecpd::simulation

namespace ecpd::simulation {
namespace {

// The power budget's quadratures are integrated as states under the same error control as
// the motion (so that the identity's evidence is as accurate as the motion, even where the
// gains run away); they change the steps, but the motion with and without them agrees within
// the integration error (the tuner, which skips them, optimises the motion the verification
// checks). Twin: a looser tolerance moves it by more than that bound. (Sampled runs as written
// are chaotic: there any difference grows to centiradians, so they are not compared.)
// The budget's quadratures ride along in the error control (integrators/ode.h Tolerances), so
// they change the step sequence; what must hold is that the motion stays as accurate as the
// run's tolerance asks, with or without them: within 10·rtol (rad) of a run at rtol 1e-11.
TEST(ClosedLoop, ThePowerBudgetLeavesTheMotionWithinTheIntegrationError) {
  const char* file = "scenarios/ideal-elbow-adaptive-30N.yaml";
  const Scenario sc = loadScenario(bundled(file), {"duration=3.0"});
  const RunResult with = runScenario(sc), without = runScenario(sc, {}, false);
  ASSERT_TRUE(with.budgeted);
  ASSERT_FALSE(without.budgeted);
  const RunResult tight =
      runScenario(loadScenario(bundled(file),
                               {"duration=3.0", "integrator.rtol=1e-11", "integrator.atol=1e-13"}),
                  {}, false);
  const double bound = 10 * sc.tolerances.rtol;
  EXPECT_LT(maxJointDifference(with, tight), bound);
  EXPECT_LT(maxJointDifference(without, tight), bound);
  // The twin: a run at rtol 1e-6 is not that close, so the bound can fail.
  const RunResult loose =
      runScenario(loadScenario(bundled(file), {"duration=3.0", "integrator.rtol=1e-6"}), {}, false);
  EXPECT_GT(maxJointDifference(loose, tight), bound);
}

}  // namespace
}  // namespace ecpd::simulation
