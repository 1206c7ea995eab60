// One immutable model per URDF, shared by scenarios and threads; a workspace per thread
// (model/model_cache.h, model/robot_model.h).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <thread>

#include "common/paths.h"
#include "model/model_cache.h"
#include "model/robot_model.h"
#include "simulation/scenario.h"
#include "tests/cli_fixture.h"

namespace ecpd {
namespace {

using testing::slurp;

class SharedModel : public testing::TestFolder {
 protected:
  SharedModel() : TestFolder("ecpd_model_cache_") {}
  // A copy of the bundled URDF in the test's folder, so that the cache has not seen it yet.
  std::string urdfCopy(const std::string& name, const std::string& text) {
    return write(name, text);
  }
  std::string scenarioOn(const std::string& urdf, const std::string& extra = "") {
    return "name: s\nmodel: {urdf: " + urdf + extra +
           "}\ncontroller: {type: pd}\n"
           "initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}\nduration: 0.1\n";
  }
};

TEST_F(SharedModel, ScenariosNamingTheSameModelShareIt) {
  const std::string urdf = urdfCopy("arm.urdf", slurp(bundledFile(kBundledUrdf)));
  const simulation::Scenario a = simulation::parseScenario(scenarioOn(urdf), "a.yaml");
  const simulation::Scenario b = simulation::parseScenario(scenarioOn(urdf), "b.yaml");
  EXPECT_EQ(simulation::controllerModel(a), simulation::controllerModel(b));
  EXPECT_EQ(simulation::plantModel(a), simulation::controllerModel(a));  // mass_scale 1
}

// Negative twin: what makes a different model gets one.
TEST_F(SharedModel, ADifferentMassScaleArmatureOrFileGetsItsOwn) {
  const std::string text = slurp(bundledFile(kBundledUrdf));
  const std::string urdf = urdfCopy("arm.urdf", text);
  const simulation::Scenario plain = simulation::parseScenario(scenarioOn(urdf), "a.yaml");
  const simulation::Scenario heavy =
      simulation::parseScenario(scenarioOn(urdf, ", mass_scale: 1.1"), "b.yaml");
  const simulation::Scenario rotors =
      simulation::parseScenario(scenarioOn(urdf, ", armature: 0.01"), "c.yaml");
  EXPECT_EQ(simulation::controllerModel(heavy), simulation::controllerModel(plain));
  EXPECT_NE(simulation::plantModel(heavy), simulation::controllerModel(heavy));
  EXPECT_DOUBLE_EQ(simulation::plantModel(heavy)->chain().bodies[0].mass.mass,
                   1.1 * simulation::controllerModel(heavy)->chain().bodies[0].mass.mass);
  EXPECT_NE(simulation::controllerModel(rotors), simulation::controllerModel(plain));
  EXPECT_TRUE(simulation::controllerModel(rotors)->hasArmature());
  // The same bytes under another name: its own chain (the path is in its messages).
  const std::string other = urdfCopy("other.urdf", text);
  EXPECT_NE(model::sharedChain(other, {}), model::sharedChain(urdf, {}));
}

TEST_F(SharedModel, EachUrdfIsParsedOnceAndAgainOnlyWhenItChanges) {
  const std::string text = slurp(bundledFile(kBundledUrdf));
  const std::string urdf = urdfCopy("arm.urdf", text);
  const long before = model::modelCacheStatistics().chains_parsed;
  for (int i = 0; i < 5; ++i) simulation::parseScenario(scenarioOn(urdf), "s.yaml");
  EXPECT_EQ(model::modelCacheStatistics().chains_parsed, before + 1);
  const auto first = model::sharedChain(urdf, {});
  // The file rewritten with a heavier first link: parsed again, and the new mass is seen.
  const std::string from = "<mass value=\"";
  std::string heavier = text;
  const auto at = heavier.find(from, heavier.find("arm_right_1_link")) + from.size();
  heavier.insert(at, "1");  // "2.7" → "12.7" kg, say
  urdfCopy("arm.urdf", heavier);
  const auto second = model::sharedChain(urdf, {});
  EXPECT_EQ(model::modelCacheStatistics().chains_parsed, before + 2);
  EXPECT_NE(first, second);
  EXPECT_GT(second->bodies[0].mass.mass, first->bodies[0].mass.mass + 9.0);
}

// The model is shared and never written: threads, each with its own workspace, compute bit for
// bit what one workspace computes alone. (Under scripts/sanitize.sh's ThreadSanitizer build a
// write to shared state would also be reported as a race.)
TEST(SharedModelThreads, WorkspacesOnOneModelAgreeBitForBitWithASequentialRun) {
  const auto model = model::sharedModel(bundledFile(kBundledUrdf), {});
  constexpr int kStates = 60;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<Eigen::VectorXd> qs, qds;
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q(7), qd(7);
    for (int i = 0; i < 7; ++i) q[i] = u(rng), qd[i] = u(rng);
    qs.push_back(q);
    qds.push_back(qd);
  }
  // Every query family: the tree's (q̈, G, T, ∂M/∂q) and Simbody's (M, c, J).
  auto results = [&](model::RobotWorkspace& ws, int s) {
    std::vector<double> out;
    auto add = [&out](const Eigen::MatrixXd& m) {
      out.insert(out.end(), m.data(), m.data() + m.size());
    };
    const Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(7, -3.0, 3.0);
    add(ws.forwardDynamics(qs[s], qds[s], tau));
    add(ws.gravity(qs[s]));
    add(Eigen::MatrixXd::Constant(1, 1, ws.kineticEnergy(qs[s], qds[s])));
    add(ws.coriolisMatrix(qs[s], qds[s]));
    add(ws.massMatrix(qs[s]));
    add(ws.coriolis(qs[s], qds[s]));
    add(ws.pointJacobian(qs[s], "arm_right_7_link", Eigen::Vector3d(0, 0, -0.1)));
    return out;
  };
  std::vector<std::vector<double>> alone(kStates);
  {
    model::RobotWorkspace ws(*model);
    for (int s = 0; s < kStates; ++s) alone[s] = results(ws, s);
  }
  std::vector<std::vector<double>> threaded(kStates);
  {
    std::vector<std::thread> threads;
    for (int t = 0; t < 2; ++t)
      threads.emplace_back([&, t] {
        model::RobotWorkspace ws(*model);
        for (int s = t; s < kStates; s += 2) threaded[s] = results(ws, s);
      });
    for (auto& th : threads) th.join();
  }
  for (int s = 0; s < kStates; ++s) {
    ASSERT_EQ(threaded[s].size(), alone[s].size());
    EXPECT_EQ(std::memcmp(threaded[s].data(), alone[s].data(), alone[s].size() * sizeof(double)), 0)
        << "state " << s;
  }
}

}  // namespace
}  // namespace ecpd
