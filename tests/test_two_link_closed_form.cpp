// The two-link planar arm, whose M, C and G are known in closed form (e.g. Spong, Hutchinson &
// Vidyasagar, "Robot Modeling and Control", §7.4.1), through the whole URDF → Simbody path;
// then the same arm on a prismatic cart, with fixed joints, a tool link below the tip and a
// joint off the chain held at 0, whose lumped masses the closed form combines by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/robot_model.h"
#include "model/urdf_chain.h"
#include "tests/urdf_writer.h"
#include "verification/dynamics_properties.h"

namespace ecpd {
namespace {

using testing::TestJoint;
using testing::TestLink;
using testing::UrdfWriter;
using verification::relativeDifference;

constexpr double kG = 9.81;

// Planar parameters: mass, distance of the COM from the joint along the link, inertia about
// the COM about the joint axis (z). l1 is link 1's length.
struct Planar {
  double m0 = 0.0;  // the cart (variant with a prismatic joint only)
  double m1, lc1, I1, l1;
  double m2, lc2, I2;
};

// A valid 3-D central inertia whose zz entry is `izz`; the products of inertia must not leak
// into the planar dynamics.
Eigen::Matrix3d inertiaWithZz(double izz) {
  Eigen::Matrix3d I;
  I << 0.9 * izz, 0.02 * izz, 0.04 * izz, 0.02 * izz, 0.95 * izz, -0.03 * izz, 0.04 * izz,
      -0.03 * izz, izz;
  return I;
}

struct ClosedForm {
  Eigen::MatrixXd M, C;
  Eigen::VectorXd G;
};

// q = (q1, q2) or (x, q1, q2) with the cart; gravity along −y, angles from the x axis.
ClosedForm closedForm(const Planar& p, bool cart, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& qd) {
  const int o = cart ? 1 : 0;
  const double q1 = q[o], q2 = q[o + 1], w1 = qd[o], w2 = qd[o + 1];
  const double s1 = std::sin(q1), c1 = std::cos(q1), s2 = std::sin(q2), c2 = std::cos(q2);
  const double s12 = std::sin(q1 + q2), c12 = std::cos(q1 + q2);
  const double M22 = p.m2 * p.lc2 * p.lc2 + p.I2;
  const double M12 = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.I2;
  const double M11 = p.m1 * p.lc1 * p.lc1 + p.I1 +
                     p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2 * p.l1 * p.lc2 * c2) + p.I2;
  const double h = -p.m2 * p.l1 * p.lc2 * s2;
  const double a = p.m1 * p.lc1 + p.m2 * p.l1, b = p.m2 * p.lc2;
  const int n = 2 + o;
  ClosedForm f{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::Zero(n)};
  f.M(o, o) = M11;
  f.M(o, o + 1) = f.M(o + 1, o) = M12;
  f.M(o + 1, o + 1) = M22;
  f.C(o, o) = h * w2;
  f.C(o, o + 1) = h * (w1 + w2);
  f.C(o + 1, o) = -h * w1;
  f.G(o) = a * kG * c1 + b * kG * c12;
  f.G(o + 1) = b * kG * c12;
  if (cart) {
    f.M(0, 0) = p.m0 + p.m1 + p.m2;
    f.M(0, 1) = f.M(1, 0) = -a * s1 - b * s12;
    f.M(0, 2) = f.M(2, 0) = -b * s12;
    f.C(0, 1) = (-a * c1 - b * c12) * w1 - b * c12 * w2;
    f.C(0, 2) = -b * c12 * (w1 + w2);
  }
  return f;
}

model::ChainOptions planarOptions(const std::string& base, const std::string& tip) {
  model::ChainOptions o;
  o.base = base;
  o.tip = tip;
  o.gravity = Eigen::Vector3d(0, -kG, 0);
  return o;
}

const Planar kArm{0.0, 1.3, 0.25, 0.05, 0.6, 0.9, 0.3, 0.02};

std::string plainTwoLink(const Planar& p) {
  TestJoint j1{"joint1", "revolute", "world", "link1"};
  TestJoint j2{"joint2", "revolute", "link1", "link2", Eigen::Vector3d(p.l1, 0, 0)};
  return UrdfWriter()
      .link({"world"})
      .link({"link1", p.m1, Eigen::Vector3d(p.lc1, 0, 0), Eigen::Vector3d::Zero(),
             inertiaWithZz(p.I1)})
      .link({"link2", p.m2, Eigen::Vector3d(p.lc2, 0, 0), Eigen::Vector3d::Zero(),
             inertiaWithZz(p.I2)})
      .joint(j1)
      .joint(j2)
      .str();
}

// The mixed arm, and the planar parameters its lumped bodies add up to (computed by hand).
struct Mixed {
  std::string urdf;
  Planar effective;
};

Mixed mixedArm() {
  const double m0 = 2.0;
  const double m1 = 1.3, lc1 = 0.25, I1 = 0.05, l1 = 0.6;
  const double ms = 0.2, xs = 0.45, Is = 0.001;    // sensor, off the chain on link 1
  const double m2a = 0.6, lc2a = 0.2, I2a = 0.02;  // link 2, the tip
  const double m2b = 0.3, d = 0.45, I2b = 0.005;   // tool, fixed below the tip
  TestJoint mount{"mount", "fixed", "world", "plate", Eigen::Vector3d(0.1, 0.2, 0.3)};
  TestJoint slide{"slide", "prismatic", "plate", "cart"};
  slide.axis = Eigen::Vector3d(1, 0, 0);
  TestJoint j1{"joint1", "revolute", "cart", "link1", Eigen::Vector3d(0, 0, 0)};
  TestJoint sensor{"sensor_joint", "revolute", "link1", "sensor", Eigen::Vector3d(0.4, 0, 0)};
  sensor.axis = Eigen::Vector3d(0, 1, 0);
  TestJoint j2{"joint2", "revolute", "link1", "link2", Eigen::Vector3d(l1, 0, 0)};
  TestJoint tool{
      "tool_joint", "fixed", "link2", "tool", Eigen::Vector3d(d, 0, 0), Eigen::Vector3d(0, 0, 0.7)};
  Mixed out;
  out.urdf =
      UrdfWriter()
          .link({"world"})
          .link({"plate"})
          .link({"cart", m0, Eigen::Vector3d(0.05, -0.02, 0.01), Eigen::Vector3d::Zero(),
                 inertiaWithZz(0.1)})
          .link(
              {"link1", m1, Eigen::Vector3d(lc1, 0, 0), Eigen::Vector3d::Zero(), inertiaWithZz(I1)})
          .link({"sensor", ms, Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d::Zero(),
                 inertiaWithZz(Is)})
          .link({"link2", m2a, Eigen::Vector3d(lc2a, 0, 0), Eigen::Vector3d::Zero(),
                 inertiaWithZz(I2a)})
          .link({"tool", m2b, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), inertiaWithZz(I2b)})
          .joint(mount)
          .joint(slide)
          .joint(j1)
          .joint(sensor)
          .joint(j2)
          .joint(tool)
          .str();
  Planar& e = out.effective;
  e.m0 = m0;
  e.l1 = l1;
  e.m1 = m1 + ms;
  e.lc1 = (m1 * lc1 + ms * xs) / e.m1;
  e.I1 = I1 + m1 * std::pow(lc1 - e.lc1, 2) + Is + ms * std::pow(xs - e.lc1, 2);
  e.m2 = m2a + m2b;
  e.lc2 = (m2a * lc2a + m2b * d) / e.m2;
  e.I2 = I2a + m2a * std::pow(lc2a - e.lc2, 2) + I2b + m2b * std::pow(d - e.lc2, 2);
  return out;
}

void expectClosedForm(model::RobotWorkspace& robot, const Planar& p, bool cart, int states) {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-3.0, 3.0);
  const int n = robot.dof();
  for (int s = 0; s < states; ++s) {
    Eigen::VectorXd q(n), qd(n);
    for (int i = 0; i < n; ++i) {
      q[i] = angle(rng);
      qd[i] = rate(rng);
    }
    const ClosedForm f = closedForm(p, cart, q, qd);
    EXPECT_LT(relativeDifference(robot.massMatrix(q), f.M), 1e-12) << "M at state " << s;
    EXPECT_LT(relativeDifference(robot.gravity(q), f.G), 1e-12) << "G at state " << s;
    EXPECT_LT(relativeDifference(robot.coriolisMatrix(q, qd), f.C), 1e-12) << "C at state " << s;
    EXPECT_LT(relativeDifference(robot.coriolis(q, qd), f.C * qd), 1e-12) << "c at state " << s;
    // For the Christoffel C, Ṁ = C + Cᵀ.
    EXPECT_LT(relativeDifference(robot.massMatrixDerivative(q, qd), f.C + f.C.transpose()), 1e-12);
    EXPECT_NEAR(robot.kineticEnergy(q, qd), 0.5 * qd.dot(f.M * qd), 1e-12 * qd.dot(f.M * qd));
    const Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(n, -2.0, 3.0);
    const Eigen::VectorXd qdd_expected = f.M.ldlt().solve(tau - f.C * qd - f.G);
    EXPECT_LT(relativeDifference(robot.forwardDynamics(q, qd, tau), qdd_expected), 1e-11);
  }
}

TEST(TwoLinkClosedForm, MatchesSimbodyEverywhere) {
  const model::RobotModel robot_model(
      model::parseUrdfChain(plainTwoLink(kArm), "two-link", planarOptions("world", "link2")));
  model::RobotWorkspace robot(robot_model);
  ASSERT_EQ(robot.dof(), 2);
  expectClosedForm(robot, kArm, false, 200);
}

TEST(TwoLinkClosedForm, WithPrismaticCartFixedJointsAndLumpedLinks) {
  const Mixed arm = mixedArm();
  const model::RobotModel robot_model(
      model::parseUrdfChain(arm.urdf, "mixed", planarOptions("world", "link2")));
  model::RobotWorkspace robot(robot_model);
  ASSERT_EQ(robot.dof(), 3);
  EXPECT_EQ(robot.chain().jointNames(), (std::vector<std::string>{"slide", "joint1", "joint2"}));
  EXPECT_EQ(robot.chain().bodies[1].links, (std::vector<std::string>{"link1", "sensor"}));
  EXPECT_EQ(robot.chain().bodies[2].links, (std::vector<std::string>{"link2", "tool"}));
  expectClosedForm(robot, arm.effective, true, 200);
}

// Negative twin: the comparison must notice a wrong model. The closed form of an arm whose
// off-chain sensor was forgotten differs from the real one far beyond the tolerance.
TEST(TwoLinkClosedForm, DetectsAWronglyLumpedModel) {
  Mixed arm = mixedArm();
  Planar wrong = arm.effective;
  wrong.m1 -= 0.2;  // as if the sensor off the chain had been ignored
  const model::RobotModel robot_model(
      model::parseUrdfChain(arm.urdf, "mixed", planarOptions("world", "link2")));
  model::RobotWorkspace robot(robot_model);
  Eigen::VectorXd q(3), qd(3);
  q << 0.1, 0.4, -0.7;
  qd << 0.3, -1.0, 2.0;
  const ClosedForm f = closedForm(wrong, true, q, qd);
  EXPECT_GT(relativeDifference(robot.massMatrix(q), f.M), 1e-3);
  EXPECT_GT(relativeDifference(robot.gravity(q), f.G), 1e-3);
}

}  // namespace
}  // namespace ecpd
