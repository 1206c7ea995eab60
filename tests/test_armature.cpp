// Armature (reflected rotor inertia) and the SRDF that gives it: the two-link arm's closed form
// with diag(A) added, TALOS against a dense solve, the SRDF reader's values and its refusals,
// and the Simbody integrators' refusal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/errors.h"
#include "common/paths.h"
#include "model/armature.h"
#include "model/robot_model.h"
#include "model/urdf_chain.h"
#include "simulation/closed_loop.h"
#include "simulation/scenario.h"
#include "simulation/scenario_list.h"
#include "tests/urdf_writer.h"
#include "verification/campaign.h"
#include "verification/dynamics_properties.h"

namespace ecpd {
namespace {

using testing::TestJoint;
using testing::UrdfWriter;
using verification::relativeDifference;

constexpr double kG = 9.81;
// Two-link planar arm (Spong, Hutchinson & Vidyasagar, §7.4.1): m, l_c, I_zz about the COM.
constexpr double m1 = 1.3, lc1 = 0.25, I1 = 0.05, l1 = 0.6, m2 = 0.9, lc2 = 0.3, I2 = 0.02;

Eigen::Matrix3d inertiaZz(double izz) { return Eigen::Vector3d(izz, izz, izz).asDiagonal(); }

model::Chain twoLink() {
  TestJoint j1{"joint1", "revolute", "world", "link1"};
  TestJoint j2{"joint2", "revolute", "link1", "link2", Eigen::Vector3d(l1, 0, 0)};
  const std::string urdf =
      UrdfWriter()
          .link({"world"})
          .link({"link1", m1, Eigen::Vector3d(lc1, 0, 0), Eigen::Vector3d::Zero(), inertiaZz(I1)})
          .link({"link2", m2, Eigen::Vector3d(lc2, 0, 0), Eigen::Vector3d::Zero(), inertiaZz(I2)})
          .joint(j1)
          .joint(j2)
          .str();
  model::ChainOptions o;
  o.base = "world";
  o.tip = "link2";
  o.gravity = Eigen::Vector3d(0, -kG, 0);
  return model::parseUrdfChain(urdf, "two-link", o);
}

// M, c = C q̇ and G of the two-link arm in closed form, with the armature A on M's diagonal.
struct TwoLinkForm {
  Eigen::Matrix2d M;
  Eigen::Vector2d c, G;
};
TwoLinkForm closedForm(const Eigen::Vector2d& A, const Eigen::Vector2d& q,
                       const Eigen::Vector2d& qd) {
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double h = -m2 * l1 * lc2 * s2;
  TwoLinkForm f;
  f.M(0, 0) = m1 * lc1 * lc1 + I1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I2 + A[0];
  f.M(0, 1) = f.M(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2;
  f.M(1, 1) = m2 * lc2 * lc2 + I2 + A[1];
  f.c << h * qd[1] * qd[0] + h * (qd[0] + qd[1]) * qd[1], -h * qd[0] * qd[0];
  f.G << (m1 * lc1 + m2 * l1) * kG * std::cos(q[0]) + m2 * lc2 * kG * std::cos(q[0] + q[1]),
      m2 * lc2 * kG * std::cos(q[0] + q[1]);
  return f;
}

TEST(Armature, TwoLinkClosedFormWithArmature) {
  const Eigen::Vector2d A(0.3, 0.07);
  model::Chain chain = twoLink();
  model::setArmature(chain, A, "test");
  const model::RobotModel robot_model(chain);
  model::RobotWorkspace robot(robot_model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-3.0, 3.0);
  for (int s = 0; s < 50; ++s) {
    const Eigen::Vector2d q(angle(rng), angle(rng)), qd(rate(rng), rate(rng)),
        tau(rate(rng), rate(rng));
    const TwoLinkForm f = closedForm(A, q, qd);
    EXPECT_LT(relativeDifference(robot.massMatrix(q), f.M), 1e-12) << s;
    EXPECT_NEAR(robot.kineticEnergy(q, qd), 0.5 * qd.dot(f.M * qd), 1e-12 * qd.dot(f.M * qd)) << s;
    EXPECT_LT(relativeDifference(robot.coriolis(q, qd), f.c), 1e-11)
        << s;  // A is constant: c unchanged
    EXPECT_LT(relativeDifference(robot.forwardDynamics(q, qd, tau),
                                 Eigen::Vector2d(f.M.ldlt().solve(tau - f.c - f.G))),
              1e-11)
        << s;
  }
}

// Negative twin: the same comparison tells an arm without its armature from one with it.
TEST(Armature, ClosedFormTellsTheArmatureMissing) {
  const model::RobotModel robot_model(twoLink());  // no armature
  model::RobotWorkspace robot(robot_model);
  const Eigen::Vector2d q(0.3, -0.8), qd(1.0, -2.0), tau(1.0, 0.5);
  const TwoLinkForm f = closedForm(Eigen::Vector2d(0.3, 0.07), q, qd);
  EXPECT_GT(relativeDifference(robot.massMatrix(q), f.M), 1e-2);
  EXPECT_GT(relativeDifference(robot.forwardDynamics(q, qd, tau),
                               Eigen::Vector2d(f.M.ldlt().solve(tau - f.c - f.G))),
            1e-2);
}

// TALOS with the SRDF armature: forward dynamics against a dense solve of Simbody's own M (calcM)
// plus diag(A), with Simbody's c and G, and with point forces through Jᵀ f.
TEST(Armature, TalosForwardDynamicsIsADenseSolveWithTheArmature) {
  model::Chain chain = model::loadUrdfChain(bundledFile(kBundledUrdf), {});
  const Eigen::VectorXd A = model::armatureFromRotorParams(
      model::loadSrdfRotorParams(bundledFile("model/talos/talos_right_arm.srdf")), chain, "srdf");
  model::setArmature(chain, A, "test");
  const model::RobotModel with_model(chain);
  model::RobotWorkspace with(with_model);
  const model::RobotModel without_model(model::loadUrdfChain(bundledFile(kBundledUrdf), {}));
  model::RobotWorkspace without(without_model);
  ASSERT_TRUE(with_model.hasArmature());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = with.dof();
  for (int s = 0; s < 20; ++s) {
    Eigen::VectorXd q(n), qd(n), tau(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = 2 * u(rng), tau[i] = 5 * u(rng);
    std::vector<model::PointForce> forces{
        with_model.pointOnBody("arm_right_5_link", Eigen::Vector3d(0.01, 0, -0.05))};
    forces[0].force_world = Eigen::Vector3d(3 * u(rng), 3 * u(rng), 3 * u(rng));
    // Independent of RobotModel's armature path: the rigid-body M, c, G from the model without it.
    Eigen::MatrixXd M = without.massMatrix(q);
    M.diagonal() += A;
    const Eigen::VectorXd rhs =
        tau + without.generalizedForce(q, forces) - without.coriolis(q, qd) - without.gravity(q);
    const Eigen::VectorXd expected = M.ldlt().solve(rhs);
    EXPECT_LT(relativeDifference(with.forwardDynamics(q, qd, tau, forces), expected), 1e-10) << s;
    EXPECT_LT(relativeDifference(with.massMatrix(q), M), 1e-14) << s;
    EXPECT_NEAR(with.kineticEnergy(q, qd), 0.5 * qd.dot(M * qd), 1e-12 * qd.dot(M * qd)) << s;
    // and it differs from Simbody's articulated-body answer (which has no armature)
    EXPECT_GT(relativeDifference(without.forwardDynamics(q, qd, tau, forces), expected), 1e-3) << s;
  }
}

TEST(Srdf, TheBundledFileGivesPinocchiosArmature) {
  const auto params = model::loadSrdfRotorParams(bundledFile("model/talos/talos_right_arm.srdf"));
  ASSERT_EQ(params.size(), 7u);
  for (const auto& [name, p] : params) {
    EXPECT_EQ(p.rotor_inertia, 1e-5) << name;
    EXPECT_EQ(p.gear_ratio, 100.0) << name;
    EXPECT_NEAR(p.armature(), 0.1, 1e-15) << name;  // 1e-5 × 100²
  }
  model::Chain chain = model::loadUrdfChain(bundledFile(kBundledUrdf), {});
  const Eigen::VectorXd a = model::armatureFromRotorParams(params, chain, "srdf");
  EXPECT_TRUE(a.isApprox(Eigen::VectorXd::Constant(7, 0.1), 1e-15));
}

TEST(Srdf, JointsMissingFromTheSrdfGetZeroAndANote) {
  const auto params = model::parseSrdfRotorParams(
      R"(<robot name="r"><rotor_params><joint name="arm_right_4_joint" mass="2e-4" gear_ratio="50"/>
         <joint name="leg_left_1_joint" mass="1" gear_ratio="1"/></rotor_params></robot>)",
      "part.srdf");
  model::Chain chain = model::loadUrdfChain(bundledFile(kBundledUrdf), {});
  const std::size_t notes_before = chain.notes.size();
  const Eigen::VectorXd a = model::armatureFromRotorParams(params, chain, "part.srdf");
  EXPECT_NEAR(a[3], 2e-4 * 50 * 50, 1e-15);
  EXPECT_EQ(a.sum(), a[3]);
  EXPECT_EQ(chain.notes.size() - notes_before, 6u);  // one per joint the SRDF leaves out
}

std::string srdfRejection(const std::string& xml) {
  try {
    model::parseSrdfRotorParams(xml, "bad.srdf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Srdf, RefusesBrokenFilesNamingTheJointAndAttribute) {
  const auto wrap = [](const std::string& joints) {
    return "<robot name=\"r\"><rotor_params>" + joints + "</rotor_params></robot>";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"<robot", "not valid XML"},
      {"<srdf/>", "<robot> root"},
      {"<robot name=\"r\"/>", "no <rotor_params>"},
      {wrap("<joint name=\"j\" mass=\"nan\" gear_ratio=\"100\"/>"),
       "mass=\"nan\", expected a finite number"},
      {wrap("<joint name=\"j\" mass=\"1e-5\" gear_ratio=\"-100\"/>"),
       "gear_ratio=-100, expected ≥ 0"},
      {wrap("<joint name=\"j\" mass=\"-1e-5\" gear_ratio=\"100\"/>"), "mass=-1e-05, expected ≥ 0"},
      {wrap("<joint name=\"j\" gear_ratio=\"100\"/>"), "missing attribute 'mass'"},
      {wrap("<joint name=\"j\" mass=\"1e-5\" gear_ratio=\"1e999\"/>"), "expected a finite number"},
      {wrap("<joint name=\"j\" mass=\"1e-5x\" gear_ratio=\"1\"/>"), "expected a finite number"},
      {wrap("<joint mass=\"1\" gear_ratio=\"1\"/>"), "without a name"},
      {wrap("<link name=\"j\"/>"), "holds <link>"},
      {wrap("<joint name=\"j\" mass=\"1\" gear_ratio=\"1\"/><joint name=\"j\" mass=\"1\" "
            "gear_ratio=\"1\"/>"),
       "listed twice"},
  };
  for (const auto& [xml, expected] : cases) {
    const std::string message = srdfRejection(xml);
    EXPECT_NE(message.find("bad.srdf"), std::string::npos) << xml << "\n" << message;
    EXPECT_NE(message.find(expected), std::string::npos) << xml << "\n" << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Armature, RobotModelRefusesNegativeOrNonFiniteArmature) {
  for (double bad : {-0.1, double(NAN), double(INFINITY)}) {
    model::Chain chain = twoLink();
    chain.joints[1].armature = bad;
    EXPECT_THROW(model::RobotModel{chain}, InputError) << bad;
    EXPECT_THROW(model::setArmature(chain, Eigen::Vector2d(0.1, bad), "f"), InputError) << bad;
  }
}

const char* kScenario = R"(
name: armature-probe
model: {srdf: model/talos/talos_right_arm.srdf}
controller: {type: adaptive, kp0: 10, kd0: 6, kd_max: 20, energy_limit: 0.8}
initial: {q: [0, -1, 0, 0, 0, 0, 0]}
duration: 0.05
)";

std::string scenarioRejection(const std::vector<std::string>& overrides) {
  try {
    simulation::parseScenario(kScenario, "probe.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmatureScenario, SrdfAndArmatureReachThePlantAndTheController) {
  const simulation::Scenario sc = simulation::parseScenario(kScenario, "probe.yaml");
  EXPECT_TRUE(sc.armature.isApprox(Eigen::VectorXd::Constant(7, 0.1)));
  const simulation::Scenario one =
      simulation::parseScenario(kScenario, "probe.yaml", {"model.armature=0.25"});
  EXPECT_TRUE(one.armature.isApprox(Eigen::VectorXd::Constant(7, 0.25)));  // overrides the SRDF
  const simulation::Scenario per = simulation::parseScenario(
      kScenario, "probe.yaml", {"model.armature=[0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]"});
  EXPECT_DOUBLE_EQ(per.armature[6], 0.6);
  // The run's T is the plant's ½ q̇ᵀ (M + A) q̇.
  const simulation::RunResult run = simulation::runScenario(sc, {}, false);
  const model::RobotModel rigid_model(model::loadUrdfChain(bundledFile(kBundledUrdf), {}));
  model::RobotWorkspace rigid(rigid_model);
  const auto& row = run.trace.back();
  ASSERT_GT(row.qd.norm(), 0.0);
  EXPECT_NEAR(
      row.T,
      rigid.kineticEnergy(row.q, row.qd) + 0.5 * row.qd.dot(sc.armature.cwiseProduct(row.qd)),
      1e-12 * row.T);
}

TEST(ArmatureScenario, RefusesBadArmatureAndSimbodyIntegratorsNamingTheField) {
  EXPECT_NE(scenarioRejection({"model.armature=-0.1"}).find("probe.yaml: model.armature: -0.1"),
            std::string::npos);
  EXPECT_NE(
      scenarioRejection({"model.armature=.nan"}).find("model.armature: expected a finite number"),
      std::string::npos);
  EXPECT_NE(
      scenarioRejection({"model.armature=[1, 2]"}).find("model.armature: 2 values, expected 7"),
      std::string::npos);
  EXPECT_NE(scenarioRejection({"model.srdf=nowhere.srdf"}).find("model.srdf:"), std::string::npos);
  EXPECT_NE(scenarioRejection({"model.srdf=../../etc/passwd"}).find("model.srdf:"),
            std::string::npos);
  for (const char* method : {"simbody-rkm", "simbody-cpodes"}) {
    const std::string m = scenarioRejection({std::string("integrator.method=") + method});
    EXPECT_NE(
        m.find(std::string("integrator.method: ") + method + " integrates Simbody's own system"),
        std::string::npos)
        << m;
  }
  // Zero armature: Simbody's integrators stay available.
  EXPECT_EQ(scenarioRejection({"model.armature=0", "integrator.method=simbody-rkm"}), "");
}

// The bundled armature campaign: every as-written experiment of the thesis campaign, each with
// the SRDF armature (loading only; `ecpd verify` runs it, docs/thesis-comparison.md reports it).
TEST(ArmatureCampaign, EveryAsWrittenExperimentWithTheSrdfArmature) {
  const verification::Campaign c =
      verification::loadCampaign(bundledFile("scenarios/thesis-campaign-armature.yaml"));
  ASSERT_EQ(c.scenarios.size(), 15u);
  for (const auto& sc : c.scenarios) {
    EXPECT_TRUE(sc.armature.isApprox(Eigen::VectorXd::Constant(7, 0.1), 1e-15)) << sc.name;
    EXPECT_EQ(sc.controller.rate_hz, 1000.0) << sc.name;  // as written: sampled at 1 kHz
    EXPECT_TRUE(sc.controller.torque_limits) << sc.name;
    EXPECT_NE(sc.name.find("-armature"), std::string::npos) << sc.name;
  }
}

// Campaign entries {file, set}: the entry's overrides apply to that file only; bad entries are
// named.
TEST(ArmatureCampaign, FileEntriesWithTheirOwnOverridesAndTheirRefusals) {
  const std::string folder = bundledFile("scenarios");
  const auto list = [&](const std::string& yaml) {
    return simulation::scenarioList(YAML::Load(yaml), folder + "/probe.yaml", "scenarios");
  };
  const auto both = list(
      "[sim-adaptive-15N.yaml, {file: sim-adaptive-15N.yaml, set: [name=x, model.armature=0.3]}]");
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].armature.sum(), 0.0);
  EXPECT_EQ(both[1].name, "x");
  EXPECT_DOUBLE_EQ(both[1].armature[6], 0.3);
  const auto rejection = [&](const std::string& yaml) {
    try {
      list(yaml);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::pair<const char*, const char*> refused[] = {
      {"[{file: sim-adaptive-15N.yaml, sets: []}]", "scenarios[0].sets: unknown key"},
      {"[{file: sim-adaptive-15N.yaml, set: name=x}]", "scenarios[0].set: expected a list"},
      {"[{file: [a], set: []}]", "scenarios[0].file: expected a scenario file name"},
      {"[{file: sim-adaptive-15N.yaml, set: [model.armature=-2]}]", "model.armature: -2"}};
  for (const auto& [yaml, expected] : refused)
    EXPECT_NE(rejection(yaml).find(expected), std::string::npos) << yaml;
}

}  // namespace
}  // namespace ecpd
