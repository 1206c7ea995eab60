#pragma once
// Rigid-body mass properties and the physical-validity checks the URDF data needs.
#include <Eigen/Geometry>
#include <string>

namespace ecpd::model {

// Mass (kg), centre of mass (m) and inertia about the centre of mass (kg·m²), all expressed
// in one frame.
struct MassProperties {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_about_com = Eigen::Matrix3d::Zero();

  // The same body expressed in frame A, given the pose of its own frame in A.
  MassProperties expressedIn(const Eigen::Isometry3d& X_A_this) const;
  // Inertia about the frame's origin (the parallel-axis theorem), as Simbody takes it.
  Eigen::Matrix3d inertiaAboutOrigin() const;
};

// Two bodies rigidly joined, both expressed in the same frame.
MassProperties combine(const MassProperties& a, const MassProperties& b);

// A central inertia is physical when it is symmetric and its principal moments are
// non-negative and satisfy the triangle inequality (each ≤ the sum of the other two). The
// equivalent test used here: the second-moment matrix Σ = ½ tr(I)·1 − I (mass distribution's
// ∫ r rᵀ dm about the centre of mass) must be positive semi-definite. Zero inertia (a point
// mass) is physical. `reason` says what is wrong when it is not.
struct InertiaValidity {
  bool valid = true;
  std::string reason;
};
InertiaValidity checkCentralInertia(const Eigen::Matrix3d& inertia_about_com);

// The opt-in repair (ChainOptions::repair_inertia): the nearest physical inertia, obtained by
// clamping the negative eigenvalues of the second-moment matrix Σ to zero (its projection, in
// the Frobenius norm, onto the positive semi-definite cone) and rebuilding I = tr(Σ)·1 − Σ.
// A physical inertia is returned unchanged up to rounding.
Eigen::Matrix3d repairCentralInertia(const Eigen::Matrix3d& inertia_about_com);

}  // namespace ecpd::model
