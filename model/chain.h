#pragma once
// A serial kinematic chain, as ecpd simulates it: the joints between a base and a tip link,
// with every rigidly attached link lumped onto the moving body it rides on. Plain data, built
// from a URDF by model/urdf_chain.h and turned into a Simbody system by model/robot_model.h.
#include <Eigen/Geometry>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "model/mass_properties.h"

namespace ecpd::model {

enum class JointType { Revolute, Continuous, Prismatic };
const char* toString(JointType type);

// Limits as the URDF gives them; ±infinity where the URDF has none (continuous joints, or no
// <limit>). Units: rad or m, N·m or N, rad/s or m/s.
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
};

// URDF <dynamics>: viscous damping (N·m·s/rad) and Coulomb friction (N·m). Kept for the
// closed loop's optional joint friction.
struct JointDynamics {
  double damping = 0.0;
  double friction = 0.0;
};

// One controlled degree of freedom. Body k of the chain is moved by joint k.
struct ChainJoint {
  std::string name;
  JointType type = JointType::Revolute;
  std::string parent_link;
  std::string child_link;  // the first link of the body this joint moves: that body's frame
  // The joint frame at q = 0 in the frame of the parent body (-1 = the base, fixed to world).
  int parent_body = -1;
  Eigen::Isometry3d X_parentbody_joint = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint (= child body) frame
  JointLimits limits;
  JointDynamics dynamics;
  // Reflected rotor inertia (kg·m², or kg for a prismatic joint): the actuator's rotor seen
  // through its gear, rotor_inertia × gear_ratio². It adds to M's diagonal only (the rotor's
  // gyroscopic coupling is neglected, as Pinocchio, Drake and MuJoCo do). URDF has no such
  // field: set from the scenario's model.armature / model.srdf (model/armature.h).
  double armature = 0.0;
};

// A moving body: the joint's child link and every link rigidly attached to it (fixed joints,
// and joints off the chain held at 0). Mass properties are expressed in the body frame.
struct ChainBody {
  std::string name;                // = the joint's child link
  std::vector<std::string> links;  // every URDF link lumped into it, itself first
  MassProperties mass;
};

// Where a URDF link sits: on which body (-1 = the base) and at which fixed pose in its frame.
struct LinkPlacement {
  int body = -1;
  Eigen::Isometry3d X_body_link = Eigen::Isometry3d::Identity();
};

struct Chain {
  std::string source;  // the URDF file, for messages
  std::string robot_name;
  std::string base;
  std::string tip;
  std::vector<ChainJoint> joints;
  std::vector<ChainBody> bodies;  // bodies[k] is moved by joints[k]
  std::map<std::string, LinkPlacement> links;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // m/s², in the base frame
  // Facts about the data worth a reviewer's eye (point masses, repaired inertias, joints
  // held at 0 off the chain); never errors.
  std::vector<std::string> notes;

  int dof() const { return static_cast<int>(joints.size()); }
  std::vector<std::string> jointNames() const;
  int jointIndex(const std::string& name) const;  // -1 if not a chain joint
  double movingMass() const;
};

}  // namespace ecpd::model
