// RobotWorkspace::forwardDynamics runs ecpd's own articulated-body algorithm
// (model/kinematic_tree.h) instead of realizing Simbody's stages. Here it is held to Simbody's full
// realization to Stage::Acceleration of the same system with gravity and the same joint
// torques as force elements, and to the equation of motion M q̈ + c + G = τ assembled from the
// model's other queries.
#include <gtest/gtest.h>

#include <random>

#include "model/robot_model.h"
#include "model/simbody_system.h"
#include "model/urdf_chain.h"
#include "tests/random_chain.h"
#include "verification/dynamics_properties.h"

namespace ecpd {
namespace {

using verification::relativeDifference;

// q̈ from Simbody's own full realization: τ becomes a force element of the system, whose
// gravity element (the workspace's Simbody system's, for Simbody's integrators) is already there.
class FullRealization {
 public:
  explicit FullRealization(model::RobotWorkspace& robot)
      : impl_(robot.simbody()), torques_(impl_.forces, impl_.matter) {
    impl_.state = impl_.system.realizeTopology();
  }
  Eigen::VectorXd accelerations(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd& tau) {
    SimTK::State& s = impl_.state;
    s.updQ() = model::toSimTK(q);
    s.updU() = model::toSimTK(qd);
    torques_.setAllMobilityForces(s, model::toSimTK(tau));
    impl_.system.realize(s, SimTK::Stage::Acceleration);
    return model::toEigen(s.getUDot());
  }

 private:
  model::RobotWorkspace::Simbody& impl_;
  SimTK::Force::DiscreteForces torques_;
};

void expectAgreement(model::RobotWorkspace& robot, std::mt19937& rng, int states) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-2.0, 2.0), torque(-5, 5);
  const int n = robot.dof();
  FullRealization full(robot);
  for (int s = 0; s < states; ++s) {
    Eigen::VectorXd q(n), qd(n), tau(n);
    for (int i = 0; i < n; ++i) {
      q[i] = angle(rng);
      qd[i] = rate(rng);
      tau[i] = torque(rng);
    }
    const Eigen::VectorXd qdd = robot.forwardDynamics(q, qd, tau);
    EXPECT_LT(relativeDifference(qdd, full.accelerations(q, qd, tau)), 1e-11) << "state " << s;
    const Eigen::VectorXd lhs =
        robot.massMatrix(q) * qdd + robot.coriolis(q, qd) + robot.gravity(q);
    EXPECT_LT(relativeDifference(lhs, tau), 1e-10) << "state " << s;
    // Negative twin: the accelerations of another torque do not satisfy this equation.
    const Eigen::VectorXd other = robot.forwardDynamics(q, qd, tau + Eigen::VectorXd::Ones(n));
    EXPECT_GT(relativeDifference(
                  robot.massMatrix(q) * other + robot.coriolis(q, qd) + robot.gravity(q), tau),
              1e-3);
  }
}

TEST(ForwardDynamics, AgreesWithSimbodysFullRealizationOnTalos) {
  model::RobotModel robot_model(
      model::loadUrdfChain(std::string(ECPD_SOURCE_DIR) + "/model/talos/talos_right_arm.urdf", {}));
  model::RobotWorkspace robot(robot_model);
  std::mt19937 rng(3);
  expectAgreement(robot, rng, 100);
}

TEST(ForwardDynamics, AgreesWithSimbodysFullRealizationOnRandomChains) {
  std::mt19937 rng(11);
  for (int c = 0; c < 16; ++c) {
    const auto chain = testing::randomChain(rng, 2 + c % 8);
    model::ChainOptions options;
    options.base = "base";
    options.tip = chain.tip;
    options.gravity = Eigen::Vector3d(1.0, -2.0, -9.0);  // not along an axis
    model::RobotModel robot_model(model::parseUrdfChain(chain.urdf, "random", options));
    model::RobotWorkspace robot(robot_model);
    SCOPED_TRACE(::testing::Message() << "chain " << c);
    expectAgreement(robot, rng, 10);
  }
}

}  // namespace
}  // namespace ecpd

namespace ecpd {
namespace {

TEST(PointForces, AreWorthJTransposeFAndEnterTheDynamicsAsSuch) {
  model::RobotModel robot_model(
      model::loadUrdfChain(std::string(ECPD_SOURCE_DIR) + "/model/talos/talos_right_arm.urdf", {}));
  model::RobotWorkspace robot(robot_model);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-1.5, 1.5), unit(-1, 1);
  for (int s = 0; s < 20; ++s) {
    Eigen::VectorXd q(7), qd(7);
    for (int i = 0; i < 7; ++i) {
      q[i] = angle(rng);
      qd[i] = unit(rng);
    }
    const Eigen::Vector3d point(0.02, -0.03, 0.1),
        force(30 * unit(rng), 30 * unit(rng), 30 * unit(rng));
    for (const std::string link :
         {"arm_right_5_link", "gripper_right_fingertip_1_link", "arm_right_2_link"}) {
      model::PointForce f = robot_model.pointOnBody(link, point);
      f.force_world = force;
      // Independent: Simbody's station Jacobian.
      const Eigen::VectorXd expected = robot.pointJacobian(q, link, point).transpose() * force;
      EXPECT_LT(verification::relativeDifference(robot.generalizedForce(q, {f}), expected), 1e-12)
          << link;
      const Eigen::VectorXd tau = Eigen::VectorXd::Constant(7, 0.5);
      EXPECT_LT(verification::relativeDifference(robot.forwardDynamics(q, qd, tau, {f}),
                                                 robot.forwardDynamics(q, qd, tau + expected)),
                1e-11);
      // Negative twin: the same force at the link's origin is worth other torques.
      EXPECT_GT(
          verification::relativeDifference(
              robot.pointJacobian(q, link, Eigen::Vector3d::Zero()).transpose() * force, expected),
          1e-4);
    }
  }
}

}  // namespace
}  // namespace ecpd
