// The bundled TALOS right arm: the seven controlled joints, the moving mass of the facts file,
// and G(q) at the thesis's start pose against an independent computation made here straight
// from the facts file (its own forward kinematics, not urdfdom, not the URDF, not Simbody).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "model/robot_model.h"
#include "model/urdf_chain.h"
#include "verification/dynamics_properties.h"

namespace ecpd {
namespace {

const std::string kUrdf = std::string(ECPD_SOURCE_DIR) + "/model/talos/talos_right_arm.urdf";
const std::string kFacts = std::string(ECPD_SOURCE_DIR) + "/model/talos/talos_right_arm.facts.json";

nlohmann::json facts() {
  std::ifstream in(kFacts);
  return nlohmann::json::parse(in);
}

Eigen::Vector3d vec(const nlohmann::json& j) {
  return Eigen::Vector3d(double(j[0]), double(j[1]), double(j[2]));
}

Eigen::Matrix3d rpy(const nlohmann::json& j) {
  return (Eigen::AngleAxisd(j[2], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(j[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(j[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// G(q) = ∂P/∂q with P = −Σ m_l g·c_l: for revolute joint i with world axis a_i through o_i,
// ∂c_l/∂q_i = a_i × (c_l − o_i) for every link l the joint moves.
Eigen::VectorXd gravityFromFacts(const Eigen::VectorXd& q) {
  const auto f = facts();
  const Eigen::Vector3d g(0, 0, -9.81);
  std::map<std::string, Eigen::Isometry3d> X;  // world pose of each link frame
  X[f["base_link"]] = Eigen::Isometry3d::Identity();
  std::map<std::string, int> controlled;
  for (int i = 0; i < 7; ++i) controlled[f["controlled_joints"][i]] = i;
  std::map<std::string, std::vector<int>> moved_by;  // link -> controlled joints above it
  std::vector<Eigen::Vector3d> axis(7), origin(7);
  for (const auto& j : f["joints"]) {  // listed parent before child
    Eigen::Isometry3d origin_pose = Eigen::Isometry3d::Identity();
    origin_pose.linear() = rpy(j["origin_rpy_rad"]);
    origin_pose.translation() = vec(j["origin_xyz_m"]);
    const Eigen::Isometry3d joint_frame = X.at(j["parent"]) * origin_pose;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    std::vector<int> above = moved_by[j["parent"]];
    if (controlled.count(j["name"])) {
      const int i = controlled[j["name"]];
      motion.linear() = Eigen::AngleAxisd(q[i], vec(j["axis"]).normalized()).toRotationMatrix();
      axis[i] = joint_frame.linear() * vec(j["axis"]).normalized();
      origin[i] = joint_frame.translation();
      above.push_back(i);
    }
    X[j["child"]] = joint_frame * motion;  // the gripper joint stays at 0
    moved_by[j["child"]] = above;
  }
  Eigen::VectorXd G = Eigen::VectorXd::Zero(7);
  for (const auto& l : f["links"]) {
    const Eigen::Vector3d c = X.at(l["name"]) * vec(l["com_xyz_m"]);
    for (int i : moved_by[l["name"]])
      G[i] -= double(l["mass_kg"]) * g.dot(axis[i].cross(c - origin[i]));
  }
  return G;
}

class Talos : public ::testing::Test {
 protected:
  Talos() : model(model::loadUrdfChain(kUrdf, model::ChainOptions{})), robot(model) {}
  model::RobotModel model;
  model::RobotWorkspace robot;
};

TEST_F(Talos, HasTheSevenControlledJointsInOrder) {
  std::vector<std::string> expected;
  for (int i = 1; i <= 7; ++i) expected.push_back("arm_right_" + std::to_string(i) + "_joint");
  EXPECT_EQ(robot.chain().jointNames(), expected);
  EXPECT_EQ(robot.chain().bodies.back().name, "arm_right_7_link");
  EXPECT_EQ(robot.chain().bodies.back().links.size(), 11u);  // link 7 + sensor, flange, gripper
}

TEST_F(Talos, MovingMassIsTheSumOfTheFactsFile) {
  double sum = 0.0;
  const nlohmann::json f = facts();
  for (const auto& l : f["links"]) sum += double(l["mass_kg"]);
  EXPECT_NEAR(robot.chain().movingMass(), sum, 1e-12);
  EXPECT_NEAR(sum, 9.458441, 1e-6);  // the facts file's 17 links
}

TEST_F(Talos, GravityAtTheThesisStartPoseMatchesTheFacts) {
  Eigen::VectorXd q(7);
  q << 0, -1, 0, 0, 0, 0, 0;
  const Eigen::VectorXd expected = gravityFromFacts(q);
  EXPECT_LT(verification::relativeDifference(robot.gravity(q), expected), 1e-12)
      << "ecpd: " << robot.gravity(q).transpose() << "\nfacts: " << expected.transpose();
  // Joint 2 holds the outstretched arm: the largest gravity torque.
  EXPECT_GT(std::abs(expected[1]), 20.0);
}

TEST_F(Talos, GravityAgreesAwayFromTheStartPoseAndDetectsAWrongPose) {
  Eigen::VectorXd q(7);
  q << 0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.3;
  EXPECT_LT(verification::relativeDifference(robot.gravity(q), gravityFromFacts(q)), 1e-12);
  Eigen::VectorXd other = q;
  other[3] += 0.05;  // negative twin: the facts at another pose do not match
  EXPECT_GT(verification::relativeDifference(robot.gravity(q), gravityFromFacts(other)), 1e-3);
}

TEST_F(Talos, ReportsTheDataQualityOfThePublishedParameters) {
  std::string notes;
  for (const auto& n : robot.chain().notes) notes += n + "\n";
  EXPECT_NE(notes.find("wrist_right_ft_link' is a point mass"), std::string::npos) << notes;
  EXPECT_NE(notes.find("gripper_right_motor_single_link"), std::string::npos) << notes;
  EXPECT_NE(notes.find("gripper_right_joint"), std::string::npos) << notes;
}

}  // namespace
}  // namespace ecpd
