#pragma once
// The Simbody side of RobotModel, for the stages that drive the system directly (the
// integrators). Everything else uses model/robot_model.h.
#include <Eigen/Core>
#include <vector>

#include "model/robot_model.h"
#include "model/simbody_guard.h"

namespace ecpd::model {

struct RobotModel::Impl {
  explicit Impl(const Chain& chain);

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  std::vector<SimTK::MobilizedBody> bodies;  // bodies[k] is moved by chain joint k
  SimTK::Vec3 gravity;
  // A scratch state for queries; RobotModel is therefore not thread-safe (one per thread).
  SimTK::State state;

  // Sets q (and q̇) and realizes exactly the stage asked for.
  void setPosition(const Eigen::VectorXd& q);
  void setPositionAndVelocity(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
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
