// The chain builder's own number checks, behind urdfdom's: urdfdom 3.0 rejects "nan" text, but
// a model can carry non-finite numbers by other routes (another urdfdom version, a model built
// in code), and the builder must refuse them naming the link or joint.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "model/urdf_chain.h"

namespace ecpd::model {
namespace {

urdf::ModelInterfaceSharedPtr talos() {
  std::ifstream in(std::string(ECPD_SOURCE_DIR) + "/model/talos/talos_right_arm.urdf");
  std::stringstream s;
  s << in.rdbuf();
  return urdf::parseURDF(s.str());
}

std::string rejection(const urdf::ModelInterface& model, const ChainOptions& options = {}) {
  try {
    chainFromUrdf(model, "talos", options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ChainFromUrdf, AcceptsTheBundledArm) {
  const auto model = talos();
  ASSERT_TRUE(model);
  EXPECT_EQ(rejection(*model), "");
  EXPECT_EQ(chainFromUrdf(*model, "talos", {}).dof(), 7);
}

TEST(ChainFromUrdf, RejectsANanMass) {
  auto model = talos();
  model->links_.at("arm_right_3_link")->inertial->mass = std::nan("");
  EXPECT_EQ(rejection(*model),
            "talos: link 'arm_right_3_link' <inertial>: mass is nan, expected a finite number");
}

TEST(ChainFromUrdf, RejectsAnInfiniteInertiaOrCentreOfMass) {
  auto model = talos();
  model->links_.at("arm_right_5_link")->inertial->origin.position.y = INFINITY;
  EXPECT_EQ(
      rejection(*model),
      "talos: link 'arm_right_5_link' <inertial>: origin xyz[1] is inf, expected a finite number");
  model = talos();
  model->links_.at("gripper_right_base_link")->inertial->iyz = -INFINITY;
  EXPECT_NE(rejection(*model).find("link 'gripper_right_base_link' <inertial>: iyz is -inf"),
            std::string::npos);
}

TEST(ChainFromUrdf, RejectsNanJointOriginAxisAndLimits) {
  auto model = talos();
  model->joints_.at("arm_right_4_joint")->parent_to_joint_origin_transform.rotation.w =
      std::nan("");
  EXPECT_NE(rejection(*model).find("joint 'arm_right_4_joint': origin rpy is nan"),
            std::string::npos);
  model = talos();
  model->joints_.at("arm_right_2_joint")->axis.z = std::nan("");
  EXPECT_NE(rejection(*model).find("joint 'arm_right_2_joint': axis[2] is nan"), std::string::npos);
  model = talos();
  model->joints_.at("arm_right_6_joint")->limits->velocity = std::nan("");
  EXPECT_NE(rejection(*model).find("joint 'arm_right_6_joint': limit velocity is nan"),
            std::string::npos);
}

TEST(ChainFromUrdf, RejectsNonFiniteGravityAndNegativeFriction) {
  const auto model = talos();
  ChainOptions options;
  options.gravity.y() = std::nan("");
  EXPECT_EQ(rejection(*model, options), "gravity[1] is nan, expected a finite number");
  auto edited = talos();
  edited->joints_.at("arm_right_1_joint")->dynamics->friction = -1.0;
  EXPECT_NE(rejection(*edited).find("<dynamics> damping 1 and friction -1 must both be ≥ 0"),
            std::string::npos);
}

}  // namespace
}  // namespace ecpd::model
