// Mass-property algebra and the physical-validity check of inertias, each with the input
// that must break it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "model/mass_properties.h"

namespace ecpd::model {
namespace {

TEST(MassProperties, CombiningTwoPointMassesGivesTheDumbbellsInertia) {
  MassProperties a, b;
  a.mass = 2.0;
  a.com = Eigen::Vector3d(1, 0, 0);
  b.mass = 1.0;
  b.com = Eigen::Vector3d(-2, 0, 0);
  const MassProperties ab = combine(a, b);
  EXPECT_DOUBLE_EQ(ab.mass, 3.0);
  EXPECT_NEAR(ab.com.norm(), 0.0, 1e-15);
  // About the common COM: I_yy = I_zz = 2·1² + 1·2² = 6, I_xx = 0.
  EXPECT_NEAR(ab.inertia_about_com(1, 1), 6.0, 1e-14);
  EXPECT_NEAR(ab.inertia_about_com(2, 2), 6.0, 1e-14);
  EXPECT_NEAR(ab.inertia_about_com(0, 0), 0.0, 1e-14);
  EXPECT_TRUE(checkCentralInertia(ab.inertia_about_com).valid);
}

TEST(MassProperties, ExpressingInAnotherFrameRotatesAndMoves) {
  MassProperties body;
  body.mass = 1.0;
  body.com = Eigen::Vector3d(0.1, 0, 0);
  body.inertia_about_com = Eigen::Vector3d(1, 2, 3).asDiagonal();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0, 0, 1);
  const MassProperties moved = body.expressedIn(X);
  EXPECT_TRUE(moved.com.isApprox(Eigen::Vector3d(0, 0.1, 1), 1e-14));
  EXPECT_NEAR(moved.inertia_about_com(0, 0), 2.0, 1e-14);  // x and y swap under 90° about z
  EXPECT_NEAR(moved.inertia_about_com(1, 1), 1.0, 1e-14);
  // Parallel axis: about the origin, I_xx gains m (y² + z²) = 1 · (0.01 + 1).
  EXPECT_NEAR(moved.inertiaAboutOrigin()(0, 0), 2.0 + 1.01, 1e-14);
}

TEST(InertiaValidity, AcceptsPhysicalAndPointMassInertias) {
  EXPECT_TRUE(checkCentralInertia(Eigen::Matrix3d::Zero()).valid);
  EXPECT_TRUE(
      checkCentralInertia(Eigen::Vector3d(1, 1, 2).asDiagonal()).valid);  // flat disc: equality
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_TRUE(
      checkCentralInertia(R * Eigen::Vector3d(1, 2, 2.5).asDiagonal() * R.transpose()).valid);
}

TEST(InertiaValidity, RejectsTriangleViolationNegativeMomentAndAsymmetry) {
  const auto triangle = checkCentralInertia(Eigen::Vector3d(1, 1, 2.5).asDiagonal());
  EXPECT_FALSE(triangle.valid);
  EXPECT_NE(triangle.reason.find("triangle inequality"), std::string::npos);
  const auto negative = checkCentralInertia(Eigen::Vector3d(-0.1, 1, 1).asDiagonal());
  EXPECT_FALSE(negative.valid);
  EXPECT_NE(negative.reason.find("negative"), std::string::npos);
  Eigen::Matrix3d asymmetric = Eigen::Matrix3d::Identity();
  asymmetric(0, 1) = 0.1;
  EXPECT_FALSE(checkCentralInertia(asymmetric).valid);
}

TEST(InertiaValidity, TheTalosGripperLinkAsPublishedIsInvalid) {
  // gripper_right_motor_single_link, from model/talos/talos_right_arm.facts.json.
  Eigen::Matrix3d I;
  I << 0.000115, 5.2e-05, 2.5e-05, 5.2e-05, 0.000153, 3.4e-05, 2.5e-05, 3.4e-05, 0.00019;
  EXPECT_FALSE(checkCentralInertia(I).valid);
  const Eigen::Matrix3d repaired = repairCentralInertia(I);
  EXPECT_TRUE(checkCentralInertia(repaired).valid);
  EXPECT_LT((repaired - I).norm(), 0.5 * I.norm());  // a repair, not a replacement
}

TEST(InertiaValidity, RepairLeavesAPhysicalInertiaUnchanged) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  const Eigen::Matrix3d I = R * Eigen::Vector3d(0.3, 0.4, 0.5).asDiagonal() * R.transpose();
  EXPECT_LT((repairCentralInertia(I) - I).norm(), 1e-14 * I.norm());
}

}  // namespace
}  // namespace ecpd::model
