#pragma once
// The Simbody side of RobotModel, for the stages that drive the system directly (the
// integrators). Everything else uses model/robot_model.h.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "model/kinematic_tree.h"
#include "model/robot_model.h"
#include "model/simbody_guard.h"
#include "model/spatial.h"

namespace ecpd::model {

struct RobotModel::Impl {
  explicit Impl(const Chain& chain);
  const Chain& chain;
  Eigen::VectorXd armature;  // per joint, kg·m² (Chain's ChainJoint::armature)
  // The dynamics queries' own recursive algorithms (model/kinematic_tree.h) and their scratch.
  KinematicTree tree;
  TreeWorkspace tree_ws;
  bool has_armature = false;  // some joint's armature is non-zero

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  std::vector<SimTK::MobilizedBody> bodies;  // bodies[k] is moved by chain joint k
  SimTK::Vec3 gravity;
  // A scratch state for queries; RobotModel is therefore not thread-safe (one per thread).
  SimTK::State state;

  // Sets q (and q̇) and realizes exactly the stage asked for. Each updQ()/updU() call
  // invalidates the state's stages, so they are taken once per call, not once per joint.
  void setPosition(const Eigen::VectorXd& q, SimTK::Stage stage = SimTK::Stage::Position);
  void setPositionAndVelocity(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                              SimTK::Stage stage = SimTK::Stage::Velocity);
  // Point forces as spatial forces at the world origin on each body, at q.
  void externalSpatialForces(const Eigen::VectorXd& q, const std::vector<PointForce>& forces,
                             std::vector<Motion>& per_body);

  // The forces Simbody's own integrators see when they realize the system to Acceleration:
  // gravity always, plus whatever this function adds (joint torques τ and point forces) at
  // (t, q, q̇). Empty: gravity alone. The model's queries never realize that far and ignore it.
  using AppliedForces =
      std::function<void(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                         Eigen::VectorXd& tau, std::vector<PointForce>& forces)>;
  AppliedForces applied_forces;

  // Scratch space reused by the queries (sized on first use).
  SimTK::Vector_<SimTK::SpatialVec> body_forces;
  std::vector<Motion> external;
  // Gravity on every body, as spatial forces at body origins in Ground (state ≥ Position).
  void gravityForces(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& forces_G) const;
  SimTK::MobilizedBodyIndex bodyIndexOf(int chain_body) const;

 private:
  std::vector<SimTK::Vec3> mass_times_com_;  // m·c per body, body frame (gravity's moment)
  std::vector<double> mass_;
};

SimTK::Vector toSimTK(const Eigen::VectorXd& v);
Eigen::VectorXd toEigen(const SimTK::Vector& v);

}  // namespace ecpd::model
