#pragma once
// The Simbody side of a RobotWorkspace, for the stages that drive the system directly (the
// Simbody integrators, the tests and benchmarks that hold the model to Simbody's operators).
// Everything else uses model/robot_model.h.
#include <Eigen/Core>
#include <vector>

#include "model/robot_model.h"
#include "model/simbody_guard.h"

namespace ecpd::model {

// A Chain as a Simbody multibody system with its own state. One per workspace: a System's
// realize() bumps mutable statistics, so a System is not shared between threads.
struct RobotWorkspace::Simbody {
  explicit Simbody(const Chain& chain);
  Simbody(const Simbody&) = delete;
  Simbody& operator=(const Simbody&) = delete;

  const Chain& chain;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  std::vector<SimTK::MobilizedBody> bodies;  // bodies[k] is moved by chain joint k
  SimTK::Vec3 gravity;
  SimTK::State state;  // the queries' state

  // Sets q (and q̇) and realizes exactly the stage asked for. Each updQ()/updU() call
  // invalidates the state's stages, so they are taken once per call, not once per joint.
  void setPosition(const Eigen::VectorXd& q, SimTK::Stage stage = SimTK::Stage::Position);
  void setPositionAndVelocity(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                              SimTK::Stage stage = SimTK::Stage::Velocity);

  // The forces Simbody's own integrators see when they realize the system to Acceleration:
  // gravity always, plus whatever `applied_forces` adds. Empty: gravity alone. The queries
  // never realize that far and ignore it. Set by the Simbody integrator that drives this
  // workspace (integrators/simbody_integrator.h), for its lifetime.
  AppliedForces applied_forces;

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
