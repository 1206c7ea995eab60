// Dynamics queries on the bundled TALOS right arm (7 joints), each at a new state per call
// (a realize cache never helps across iterations). Figures go in the issue notes; nothing here
// is asserted. Run: build/bench/model_bench [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "bench/random_states.h"

#include <random>

#include "common/paths.h"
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
  RobotWorkspace robot{model};
  std::vector<Eigen::VectorXd> qs, qds, taus;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_ForwardDynamics(benchmark::State& st) {
  auto& f = fixture();
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.robot.forwardDynamics(f.qs[i], f.qds[i], f.taus[i]));
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_ForwardDynamics);

// The same with the SRDF's 0.1 kg·m² armature on every joint: (M + A)⁻¹ by a Cholesky solve of
// the composite-rigid-body M instead of Simbody's articulated-body M⁻¹.
void BM_ForwardDynamicsWithArmature(benchmark::State& st) {
  auto& f = fixture();
  static const RobotModel model = [] {
    ecpd::model::Chain chain =
        ecpd::model::loadUrdfChain(ecpd::bundledFile(ecpd::kBundledUrdf), {});
    for (auto& j : chain.joints) j.armature = 0.1;
    return RobotModel(std::move(chain));
  }();
  RobotWorkspace robot(model);
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(robot.forwardDynamics(f.qs[i], f.qds[i], f.taus[i]));
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_ForwardDynamicsWithArmature);

void BM_MassMatrix(benchmark::State& st) {
  auto& f = fixture();
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.robot.massMatrix(f.qs[i]));
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_MassMatrix);

void BM_Gravity(benchmark::State& st) {
  auto& f = fixture();
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.robot.gravity(f.qs[i]));
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_Gravity);

void BM_CoriolisVector(benchmark::State& st) {
  auto& f = fixture();
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.robot.coriolis(f.qs[i], f.qds[i]));
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_CoriolisVector);

void BM_CoriolisMatrix(benchmark::State& st) {
  auto& f = fixture();
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.robot.coriolisMatrix(f.qs[i], f.qds[i]));
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_CoriolisMatrix);

void BM_KineticEnergy(benchmark::State& st) {
  auto& f = fixture();
  int i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.robot.kineticEnergy(f.qs[i], f.qds[i]));
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_KineticEnergy);

// What bounds forward dynamics: Simbody's stages one at a time, on the model's own system.
void BM_Simbody_RealizeToStage(benchmark::State& st) {
  auto& f = fixture();
  auto& impl = f.robot.simbody();
  const auto stage = SimTK::Stage(static_cast<int>(st.range(0)));
  st.SetLabel(stage.getName());
  int i = 0;
  for (auto _ : st) {
    for (int k = 0; k < 7; ++k) impl.state.updQ()[k] = f.qs[i][k];
    for (int k = 0; k < 7; ++k) impl.state.updU()[k] = f.qds[i][k];
    impl.system.realize(impl.state, stage);
    i = (i + 1) % Fixture::kStates;
  }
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
  int i = 0;
  for (auto _ : st) {
    impl.setPositionAndVelocity(f.qs[i], f.qds[i], SimTK::Stage::Dynamics);
    for (int k = 0; k < 7; ++k) tau[k] = f.taus[i][k];
    impl.gravityForces(impl.state, body_forces);
    impl.matter.calcAccelerationIgnoringConstraints(impl.state, tau, body_forces, udot, A_GB);
    benchmark::DoNotOptimize(udot);
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_ForwardDynamics_ViaRealizeDynamics);

// The floor of the path taken: the kinematic tree's position kinematics alone (poses, world
// screws and spatial inertias), then Simbody's for comparison.
void BM_PositionKinematicsOnly(benchmark::State& st) {
  auto& f = fixture();
  ecpd::model::TreeWorkspace ws(f.model.dof());
  int i = 0;
  for (auto _ : st) {
    f.model.tree().kinematics(f.qs[i].data(), ws);
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_PositionKinematicsOnly);

void BM_Simbody_PositionKinematicsOnly(benchmark::State& st) {
  auto& f = fixture();
  auto& impl = f.robot.simbody();
  int i = 0;
  for (auto _ : st) {
    for (int k = 0; k < 7; ++k) impl.state.updQ()[k] = f.qs[i][k];
    impl.matter.realizePositionKinematics(impl.state);
    i = (i + 1) % Fixture::kStates;
  }
}
BENCHMARK(BM_Simbody_PositionKinematicsOnly);

}  // namespace

BENCHMARK_MAIN();
