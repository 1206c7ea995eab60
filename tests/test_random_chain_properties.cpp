// Structural properties of the dynamics on random serial chains (thesis section 2.1.2):
// M symmetric positive definite; C(q, q̇) q̇ equal to Simbody's Coriolis vector; Ṁ − 2C skew
// symmetric; Ṁ equal to the finite difference of M along q̇. Every check has a negative twin:
// a deliberately wrong C or Ṁ must fail it.
#include <gtest/gtest.h>

#include <random>

#include "model/robot_model.h"
#include "model/spatial.h"
#include "model/urdf_chain.h"
#include "tests/random_chain.h"
#include "verification/dynamics_properties.h"

namespace ecpd {
namespace {

using namespace verification;

struct Sample {
  Eigen::VectorXd q, qd;
};

class RandomChains : public ::testing::Test {
 protected:
  static constexpr int kChains = 48;
  static constexpr int kStatesPerChain = 6;

  template <class Check>
  void forEachState(Check check) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-2.5, 2.5);
    for (int c = 0; c < kChains; ++c) {
      const int dof = 2 + c % 8;  // 2..9 joints
      const auto chain = testing::randomChain(rng, dof);
      model::ChainOptions options;
      options.base = "base";
      options.tip = chain.tip;
      const model::RobotModel robot_model(model::parseUrdfChain(chain.urdf, "random", options));
      model::RobotWorkspace robot(robot_model);
      ASSERT_EQ(robot.dof(), dof);
      for (int s = 0; s < kStatesPerChain; ++s) {
        Sample x{Eigen::VectorXd(dof), Eigen::VectorXd(dof)};
        for (int i = 0; i < dof; ++i) {
          x.q[i] = angle(rng);
          x.qd[i] = rate(rng);
        }
        SCOPED_TRACE(::testing::Message()
                     << "chain " << c << " (" << dof << " joints), state " << s);
        check(robot, x);
      }
    }
  }
};

// Deliberately wrong Coriolis matrices, built from the same (correct) partials ∂M/∂q.
Eigen::MatrixXd christoffelWithoutHalf(const std::vector<Eigen::MatrixXd>& dM,
                                       const Eigen::VectorXd& qd) {
  return 2.0 * model::christoffelCoriolisMatrix(dM, qd);
}
Eigen::MatrixXd firstTermOnly(const std::vector<Eigen::MatrixXd>& dM, const Eigen::VectorXd& qd) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(qd.size(), qd.size());
  for (int i = 0; i < qd.size(); ++i) C += dM[i] * qd[i];  // = Ṁ: symmetric, not Christoffel
  return C;
}

TEST_F(RandomChains, MassMatrixIsSymmetricPositiveDefinite) {
  forEachState([](model::RobotWorkspace& robot, const Sample& x) {
    const Eigen::MatrixXd M = robot.massMatrix(x.q);
    EXPECT_LT(symmetryResidual(M), 1e-13);
    EXPECT_GT(smallestEigenvalue(M), 0.0);
    // Negative twins: a skewed and an indefinite matrix must fail the same checks.
    Eigen::MatrixXd skewed = M;
    skewed(0, 1) += 0.01 * M.norm();
    EXPECT_GT(symmetryResidual(skewed), 1e-3);
    Eigen::MatrixXd indefinite = M;
    indefinite(1, 1) = -M(1, 1);
    EXPECT_LT(smallestEigenvalue(indefinite), 0.0);
  });
}

TEST_F(RandomChains, KineticEnergyIsHalfQdotMQdotAndSharedWithGravity) {
  forEachState([](model::RobotWorkspace& robot, const Sample& x) {
    const double expected = 0.5 * x.qd.dot(robot.massMatrix(x.q) * x.qd);  // Simbody's calcM
    EXPECT_NEAR(robot.kineticEnergy(x.q, x.qd), expected, 1e-12 * expected);
    Eigen::VectorXd G;
    double T = 0.0;
    robot.gravityAndKineticEnergy(x.q, x.qd, G, T);
    EXPECT_NEAR(T, expected, 1e-12 * expected);
    EXPECT_LT(relativeDifference(G, robot.gravity(x.q)), 1e-12);  // Simbody's −Jᵀ(m g)
    // Negative twin: another velocity's energy differs.
    EXPECT_GT(std::abs(robot.kineticEnergy(x.q, 1.1 * x.qd) - expected), 1e-3 * expected);
  });
}

TEST_F(RandomChains, ChristoffelCTimesQdotIsSimbodysCoriolis) {
  forEachState([](model::RobotWorkspace& robot, const Sample& x) {
    const Eigen::VectorXd c = robot.coriolis(x.q, x.qd);
    EXPECT_LT(coriolisResidual(robot.coriolisMatrix(x.q, x.qd), x.qd, c), 1e-12);
    const auto dM = robot.massMatrixPartials(x.q);
    EXPECT_GT(coriolisResidual(christoffelWithoutHalf(dM, x.qd), x.qd, c), 0.4);  // = ½ exactly
    EXPECT_GT(coriolisResidual(firstTermOnly(dM, x.qd), x.qd, c), 1e-3);
  });
}

TEST_F(RandomChains, MdotMinusTwoCIsSkewSymmetric) {
  forEachState([](model::RobotWorkspace& robot, const Sample& x) {
    const Eigen::MatrixXd Mdot = robot.massMatrixDerivative(x.q, x.qd);
    EXPECT_LT(skewSymmetryResidual(Mdot, robot.coriolisMatrix(x.q, x.qd)), 1e-13);
    // Independently of the partials: Ṁ from differencing Simbody's M.
    const double h = 1e-5;
    const Eigen::MatrixXd Mdot_fd =
        (robot.massMatrix(x.q + h * x.qd) - robot.massMatrix(x.q - h * x.qd)) / (2 * h);
    EXPECT_LT(skewSymmetryResidual(Mdot_fd, robot.coriolisMatrix(x.q, x.qd)), 1e-7);
    const auto dM = robot.massMatrixPartials(x.q);
    // Ten orders of magnitude above the tolerance the correct C meets.
    EXPECT_GT(skewSymmetryResidual(Mdot, christoffelWithoutHalf(dM, x.qd)), 1e-3);
    EXPECT_GT(skewSymmetryResidual(Mdot, firstTermOnly(dM, x.qd)), 1e-3);
  });
}

TEST_F(RandomChains, MdotIsTheFiniteDifferenceOfMAlongQdot) {
  forEachState([](model::RobotWorkspace& robot, const Sample& x) {
    const double h = 1e-5;  // central difference: truncation ~h², rounding ~ε/h, both < 1e-9
    const Eigen::MatrixXd Mdot_fd =
        (robot.massMatrix(x.q + h * x.qd) - robot.massMatrix(x.q - h * x.qd)) / (2 * h);
    EXPECT_LT(relativeDifference(robot.massMatrixDerivative(x.q, x.qd), Mdot_fd), 1e-7);
    // Negative twin: the partials paired with the wrong joint rates.
    const auto dM = robot.massMatrixPartials(x.q);
    Eigen::MatrixXd wrong = Eigen::MatrixXd::Zero(x.q.size(), x.q.size());
    for (int k = 0; k < x.q.size(); ++k) wrong += dM[k] * x.qd[(k + 1) % x.q.size()];
    EXPECT_GT(relativeDifference(wrong, Mdot_fd), 1e-3);
  });
}

TEST_F(RandomChains, PointJacobianIsTheDerivativeOfThePointsPosition) {
  forEachState([](model::RobotWorkspace& robot, const Sample& x) {
    const std::string link = robot.chain().tip;
    const Eigen::Vector3d p(0.05, -0.1, 0.2);
    const double h = 1e-6;
    const Eigen::Vector3d v_fd = (robot.pointPosition(x.q + h * x.qd, link, p) -
                                  robot.pointPosition(x.q - h * x.qd, link, p)) /
                                 (2 * h);
    const Eigen::MatrixXd J = robot.pointJacobian(x.q, link, p);
    EXPECT_LT(relativeDifference(J * x.qd, v_fd), 1e-7);
    // Negative twin: the Jacobian of the link's origin is not that of the point.
    EXPECT_GT(
        relativeDifference(robot.pointJacobian(x.q, link, Eigen::Vector3d::Zero()) * x.qd, v_fd),
        1e-4);
  });
}

}  // namespace
}  // namespace ecpd
