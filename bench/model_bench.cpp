// Dynamics queries on the bundled TALOS right arm (7 joints), each at a new state per call
// (a realize cache never helps across iterations). Figures go in the issue notes; nothing here
// is asserted. Run: build/bench/model_bench [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "bench/random_states.h"

#include <random>

#include "common/paths.h"
#include "model/model_cache.h"
#include "model/robot_model.h"
#include "model/simbody_system.h"
#include "model/urdf_chain.h"

namespace {

using ecpd::model::RobotModel;
using ecpd::model::RobotWorkspace;

struct Fixture {
  Fixture() : model(ecpd::model::loadUrdfChain(ecpd::bundledFile(ecpd::kBundledUrdf), {})) {
    ecpd::bench::RandomStates states = ecpd::bench::randomStates(model.chain(), kStates);
    qs = std::move(states.qs);
    qds = std::move(states.qds);
    taus = std::move(states.taus);
  }
  static constexpr int kStates = 64;
  RobotModel model;
  RobotWorkspace robot{model};  // the queries' workspace
  std::vector<Eigen::VectorXd> qs, qds, taus;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// Times query(f, i), one dynamics query of the fixture's model at state i, at each state in
// turn.
template <class Query>
void timeQuery(benchmark::State& st, const Query& query) {
  Fixture& f = fixture();
  ecpd::bench::atEachStateInTurn(st, Fixture::kStates,
                                 [&](int i) { benchmark::DoNotOptimize(query(f, i)); });
}

// The same with the SRDF's 0.1 kg·m² armature on every joint (A in each joint's articulated
// inertia).
RobotWorkspace& robotWithArmature() {
  static const RobotModel model = [] {
    ecpd::model::Chain chain =
        ecpd::model::loadUrdfChain(ecpd::bundledFile(ecpd::kBundledUrdf), {});
    for (auto& j : chain.joints) j.armature = 0.1;
    return RobotModel(std::move(chain));
  }();
  static RobotWorkspace robot(model);
  return robot;
}

// The dynamics queries, registered under these names in this order.
const bool kQueriesRegistered = [] {
  const auto query = [](const char* name, auto call) {
    benchmark::RegisterBenchmark(name, [call](benchmark::State& st) { timeQuery(st, call); });
  };
  query("BM_ForwardDynamics",
        [](Fixture& f, int i) { return f.robot.forwardDynamics(f.qs[i], f.qds[i], f.taus[i]); });
  query("BM_ForwardDynamicsWithArmature", [](Fixture& f, int i) {
    return robotWithArmature().forwardDynamics(f.qs[i], f.qds[i], f.taus[i]);
  });
  query("BM_MassMatrix", [](Fixture& f, int i) { return f.robot.massMatrix(f.qs[i]); });
  query("BM_Gravity", [](Fixture& f, int i) { return f.robot.gravity(f.qs[i]); });
  query("BM_CoriolisVector", [](Fixture& f, int i) { return f.robot.coriolis(f.qs[i], f.qds[i]); });
  query("BM_CoriolisMatrix",
        [](Fixture& f, int i) { return f.robot.coriolisMatrix(f.qs[i], f.qds[i]); });
  query("BM_KineticEnergy",
        [](Fixture& f, int i) { return f.robot.kineticEnergy(f.qs[i], f.qds[i]); });
  return true;
}();

// What bounds forward dynamics: Simbody's stages one at a time, on the model's own system.
void BM_Simbody_RealizeToStage(benchmark::State& st) {
  auto& f = fixture();
  auto& impl = f.robot.simbody();
  const auto stage = SimTK::Stage(static_cast<int>(st.range(0)));
  st.SetLabel(stage.getName());
  ecpd::bench::atEachStateInTurn(st, Fixture::kStates, [&](int i) {
    for (int k = 0; k < 7; ++k) impl.state.updQ()[k] = f.qs[i][k];
    for (int k = 0; k < 7; ++k) impl.state.updU()[k] = f.qds[i][k];
    impl.system.realize(impl.state, stage);
  });
}
BENCHMARK(BM_Simbody_RealizeToStage)
    ->Arg(SimTK::Stage::Position)
    ->Arg(SimTK::Stage::Velocity)
    ->Arg(SimTK::Stage::Dynamics)
    ->Arg(SimTK::Stage::Acceleration);

// The alternative forward-dynamics path: realize the system to Dynamics, then Simbody's
// articulated-body operator (what calcAcceleration requires).
void BM_ForwardDynamics_ViaRealizeDynamics(benchmark::State& st) {
  auto& f = fixture();
  auto& impl = f.robot.simbody();
  SimTK::Vector tau(7), udot;
  SimTK::Vector_<SimTK::SpatialVec> A_GB, body_forces;
  ecpd::bench::atEachStateInTurn(st, Fixture::kStates, [&](int i) {
    impl.setPositionAndVelocity(f.qs[i], f.qds[i], SimTK::Stage::Dynamics);
    for (int k = 0; k < 7; ++k) tau[k] = f.taus[i][k];
    impl.gravityForces(impl.state, body_forces);
    impl.matter.calcAccelerationIgnoringConstraints(impl.state, tau, body_forces, udot, A_GB);
    benchmark::DoNotOptimize(udot);
  });
}
BENCHMARK(BM_ForwardDynamics_ViaRealizeDynamics);

// The floor of the path taken: the kinematic tree's position kinematics alone (poses, world
// screws and spatial inertias), then Simbody's for comparison.
void BM_PositionKinematicsOnly(benchmark::State& st) {
  auto& f = fixture();
  ecpd::model::TreeWorkspace ws(f.model.dof());
  ecpd::bench::atEachStateInTurn(st, Fixture::kStates,
                                 [&](int i) { f.model.tree().kinematics(f.qs[i].data(), ws); });
}
BENCHMARK(BM_PositionKinematicsOnly);

void BM_Simbody_PositionKinematicsOnly(benchmark::State& st) {
  auto& f = fixture();
  auto& impl = f.robot.simbody();
  ecpd::bench::atEachStateInTurn(st, Fixture::kStates, [&](int i) {
    for (int k = 0; k < 7; ++k) impl.state.updQ()[k] = f.qs[i][k];
    impl.matter.realizePositionKinematics(impl.state);
  });
}
BENCHMARK(BM_Simbody_PositionKinematicsOnly);

// What a run pays for its model: before issue 10 every run parsed the URDF and built its models
// (BM_ParseAndBuildModel); now it takes the shared one (BM_SharedModel: the file read and
// compared) and makes a workspace, whose Simbody system is built only if a query needs it
// (BM_SimbodySystemOfAWorkspace).
void BM_ParseAndBuildModel(benchmark::State& st) {
  for (auto _ : st)
    benchmark::DoNotOptimize(
        RobotModel(ecpd::model::loadUrdfChain(ecpd::bundledFile(ecpd::kBundledUrdf), {})));
}
BENCHMARK(BM_ParseAndBuildModel)->Unit(benchmark::kMicrosecond);

void BM_SharedModel(benchmark::State& st) {
  for (auto _ : st) {
    const auto model = ecpd::model::sharedModel(ecpd::bundledFile(ecpd::kBundledUrdf), {});
    RobotWorkspace ws(*model);
    benchmark::DoNotOptimize(ws.dof());
  }
}
BENCHMARK(BM_SharedModel)->Unit(benchmark::kMicrosecond);

void BM_SimbodySystemOfAWorkspace(benchmark::State& st) {
  auto& f = fixture();
  for (auto _ : st) {
    RobotWorkspace ws(f.model);
    benchmark::DoNotOptimize(&ws.simbody());
  }
}
BENCHMARK(BM_SimbodySystemOfAWorkspace)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
