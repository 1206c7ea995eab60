// Scenario files: every bad field is refused with the file and the field named; --set
// overrides apply before validation; the profiles of CONTRACT.md.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "simulation/scenario.h"
#include "tests/urdf_writer.h"

namespace ecpd::simulation {
namespace {

const char* kGood = R"(
name: probe
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8, alpha: 10, beta: 0.6}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
disturbances:
  - {type: force, link: arm_right_5_link, point: [0, 0, 0], direction: {tangent_of: arm_right_2_joint},
     magnitude: 30, start: 1.0, end: 3.0, profile: step}
duration: 8.0
settle: {joint: arm_right_2_joint, band: 0.02}
)";

std::string rejection(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parseScenario(yaml, "probe.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string withLine(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// Without integrator.method the law's kind picks it (simulation/scenario.h defaultMethod); a
// method written in the file always wins.
TEST(Scenario, TheDefaultMethodFollowsTheLawsKindAndAWrittenOneWins) {
  const auto method = [](const std::string& text) {
    return parseScenario(text, "probe.yaml").method;
  };
  EXPECT_EQ(method(kGood), integrators::Method::ArkodeErk);
  const std::string continuous = withLine("type: adaptive", "type: adaptive, rate_hz: 0");
  EXPECT_EQ(method(continuous), integrators::Method::CvodeBdf);
  EXPECT_EQ(method(continuous + "integrator: {method: cvode-adams}\n"),
            integrators::Method::CvodeAdams);
  EXPECT_EQ(method(std::string(kGood) + "integrator: {method: cvode-bdf}\n"),
            integrators::Method::CvodeBdf);
}

TEST(Scenario, TheGoodOneParsesWithItsDefaults) {
  const Scenario sc = parseScenario(kGood, "probe.yaml");
  EXPECT_EQ(sc.name, "probe");
  EXPECT_EQ(sc.controller.law.kp0.size(), 7);
  EXPECT_EQ(sc.q_ref, sc.q0);  // reference.q defaults to initial.q
  EXPECT_EQ(sc.controller.rate_hz, 1000.0);
  EXPECT_EQ(sc.controller.stability, controller::Stability::Ros);
  EXPECT_EQ(sc.method, integrators::Method::ArkodeErk);  // no integrator.method, sampled law
  EXPECT_TRUE(sc.joint_stops);
  EXPECT_FALSE(sc.joint_friction);
  EXPECT_DOUBLE_EQ(sc.lastDisturbanceEnd(), 3.0);
  EXPECT_EQ(rejection(kGood), "");
}

// Scenario::wraps marks the chain's continuous joints (their error wraps), and no other.
TEST(Scenario, MarksTheContinuousJointsOfItsChain) {
  const auto dir = std::filesystem::temp_directory_path() / "ecpd-test-scenario-wraps";
  std::filesystem::create_directories(dir);
  testing::UrdfWriter urdf;
  urdf.link({"base"}).link(
      {"upper", 1.0, {0, 0, 0.1}, {0, 0, 0}, Eigen::Matrix3d::Identity() * 0.01});
  urdf.link({"lower", 1.0, {0, 0, 0.1}, {0, 0, 0}, Eigen::Matrix3d::Identity() * 0.01});
  testing::TestJoint shoulder{"shoulder", "revolute", "base", "upper"};
  testing::TestJoint wrist{"wrist", "continuous", "upper", "lower"};
  wrist.xyz = {0, 0, 0.2};
  urdf.joint(shoulder).joint(wrist);
  std::ofstream((dir / "two.urdf").string()) << urdf.str();
  const std::string yaml =
      "model: {urdf: two.urdf, base: base, tip: lower}\ncontroller: {type: pd}\nduration: 0.01\n";
  const Scenario sc = parseScenario(yaml, (dir / "two.yaml").string());
  EXPECT_EQ(sc.wraps, (std::vector<bool>{false, true}));
  const Scenario talos =
      parseScenario(kGood, "probe.yaml");  // the bundled arm: revolute joints only
  EXPECT_EQ(talos.wraps, std::vector<bool>(7, false));
}

TEST(Scenario, RefusesEachBadFieldNamingIt) {
  const std::pair<std::string, std::string> cases[] = {
      {withLine("duration: 8.0", "duration: 8.0\ncolour: red"), "probe.yaml: colour: unknown key"},
      {withLine("alpha: 10", "alpha: ten"),
       "probe.yaml: controller.alpha: expected a number, got 'ten'"},
      {withLine("kp0: 10", "kp0: [1, 2, 3]"),
       "controller.kp0: 3 values, expected 7 (one per joint)"},
      {withLine("alpha: 10", "alpha: 1"), "controller.alpha: 1, expected α > 1"},
      {withLine("beta: 0.6", "beta: 0.8"),
       "controller.beta: 0.8, expected 0 < β < energy_limit = 0.8"},
      {withLine("beta: 0.6}", "beta: 0.6, eta: 1.5}"), "controller.eta: 1.5, expected 0 < η ≤ 1"},
      {withLine("beta: 0.6}", "beta: 0.6, eta: 0}"), "controller.eta: 0, expected 0 < η ≤ 1"},
      {withLine("kd0: 6", "kd0: -6"), "controller.kd0: -6 for arm_right_1_joint is negative"},
      {withLine("link: arm_right_5_link", "link: arm_right_9_link"),
       "disturbances[0].link: 'arm_right_9_link' is not a moving link"},
      {withLine("tangent_of: arm_right_2_joint", "tangent_of: elbow"),
       "disturbances[0].direction.tangent_of: 'elbow' is not a joint"},
      {withLine("end: 3.0", "end: 0.5"), "disturbances[0].end: 0.5 s ends before it starts (1 s)"},
      {withLine("profile: step", "profile: square"),
       "disturbances[0].profile: 'square', expected step | ramp | pulse"},
      {withLine("joint: arm_right_2_joint", "joint: wrist"),
       "settle.joint: 'wrist' is not a joint"},
      {withLine("type: adaptive", "type: lqr"), "controller.type: 'lqr', expected adaptive | pd"},
      {withLine("duration: 8.0", "duration: -1"), "duration: expected > 0 s"},
      {withLine("duration: 8.0", ""), "duration: missing"},
      {withLine("duration: 8.0", "duration: 8.0\nintegrator: {method: euler}"), "cvode-bdf"},
      {withLine("beta: 0.6}", "beta: 0.6, rate_hz: 0, stability: ros}"),
       "needs a sampled controller"},
      {"controller: [1, 2", "probe.yaml: line"},
  };
  for (const auto& [yaml, expected] : cases) {
    const std::string why = rejection(yaml);
    EXPECT_NE(why.find(expected), std::string::npos)
        << "expected '" << expected << "' in '" << why << "'";
    EXPECT_EQ(why.rfind("probe.yaml", 0) == 0 || why.find("--set") == 0, true) << why;
  }
}

TEST(Scenario, SetOverridesApplyBeforeValidation) {
  const Scenario sc =
      parseScenario(kGood, "probe.yaml", {"controller.kd_max=30", "disturbances.0.magnitude=50"});
  EXPECT_DOUBLE_EQ(sc.controller.law.kd_max[3], 30.0);
  EXPECT_DOUBLE_EQ(sc.disturbances[0].magnitude, 50.0);
  EXPECT_NE(
      rejection(kGood, {"controller.alpha=0.5"}).find("controller.alpha: 0.5, expected α > 1"),
      std::string::npos);
  EXPECT_NE(rejection(kGood, {"disturbances.3.magnitude=1"}).find("index 3 out of range"),
            std::string::npos);
  EXPECT_NE(rejection(kGood, {"controller.kd_max"}).find("expected KEY=VALUE"), std::string::npos);
}

TEST(ForceProfiles, StepRampAndPulseAsTheContractDefinesThem) {
  ForceDisturbance d;
  d.magnitude = 30;
  d.start = 1;
  d.end = 3;
  d.profile = ForceProfile::Step;
  EXPECT_EQ(d.magnitudeAt(0.999), 0.0);
  EXPECT_EQ(d.magnitudeAt(1.0), 30.0);
  EXPECT_EQ(d.magnitudeAt(2.999), 30.0);
  EXPECT_EQ(d.magnitudeAt(3.0), 0.0);  // [start, end)
  d.rise = 0.5;
  EXPECT_DOUBLE_EQ(d.magnitudeAt(1.25), 15.0);
  EXPECT_EQ(d.switchTimes(), (std::vector<double>{1, 3, 1.5}));
  d.rise = 0;
  d.profile = ForceProfile::Ramp;
  EXPECT_DOUBLE_EQ(d.magnitudeAt(2.0), 15.0);
  EXPECT_EQ(d.magnitudeAt(3.0), 0.0);  // then stops
  d.profile = ForceProfile::Pulse;
  EXPECT_DOUBLE_EQ(d.magnitudeAt(2.0), 30.0);  // the half sine's peak mid-way
  EXPECT_NEAR(d.magnitudeAt(1.5), 30.0 * std::sqrt(0.5), 1e-12);
}

}  // namespace
}  // namespace ecpd::simulation
