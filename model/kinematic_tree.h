#pragma once
// The chain's rigid-body dynamics computed directly, without Simbody's generic machinery: one
// position-kinematics pass, then the recursive algorithms of Featherstone's "Rigid Body
// Dynamics Algorithms" (2008) in world coordinates — the articulated-body algorithm (ch. 7)
// for q̈, recursive Newton–Euler (ch. 5) for G, the composite-rigid-body algorithm (ch. 6)
// for M. Spatial vectors are model/spatial.h's: angular part first, at the world origin.
//
// A KinematicTree is immutable once built and may be shared by threads; everything a query
// computes goes into a TreeWorkspace, one per thread (Pinocchio's Model/Data split). Tests
// hold every result to Simbody's operators on the same chain (tests/test_forward_dynamics.cpp).
#include <Eigen/Core>
#include <vector>

#include "model/chain.h"
#include "model/spatial.h"

namespace ecpd::model {

struct TreeWorkspace;

class KinematicTree {
 public:
  explicit KinematicTree(const Chain& chain);
  int dof() const { return static_cast<int>(joints_.size()); }

  // Position kinematics at q: body poses, world joint screws S_k and world spatial inertias
  // I_k. Skipped when q equals the workspace's last q (the controller, the plant and the event
  // function ask about the same q within one right-hand side). Every query below calls it.
  void kinematics(const double* q, TreeWorkspace& ws) const;

  // q̈ = (M + A)⁻¹ (τ + τ_ext − c(q, q̇) − G(q)) by the articulated-body algorithm, with the
  // armature A added to each joint's articulated inertia D_k = S_kᵀ I^A_k S_k + A_k. `external`
  // holds one spatial force per body at the world origin ([moment; force]) or is null.
  void forwardDynamics(const double* q, const double* qd, const double* tau, const Motion* external,
                       TreeWorkspace& ws, double* qdd) const;
  // G_k(q) = S_kᵀ Σ_{b ⪰ k} I_b a_g (Newton–Euler at q̇ = q̈ = 0, gravity as the base's
  // acceleration a_g = [0; −g]) and T = ½ Σ_b v_bᵀ I_b v_b + ½ q̇ᵀ A q̇. Either may be null.
  void gravityAndKineticEnergy(const double* q, const double* qd, TreeWorkspace& ws, double* G,
                               double* T) const;
  // τ_k = S_kᵀ Σ_{b ⪰ k} f_b: the joint torques of spatial forces on the bodies (⪰: b is k's
  // body or carried by it).
  void jointTorques(const double* q, const Motion* external, TreeWorkspace& ws, double* tau) const;
  // A point fixed in body `body`'s frame, in world coordinates (body −1: the base).
  Eigen::Vector3d pointInWorld(const double* q, int body, const Eigen::Vector3d& point,
                               TreeWorkspace& ws) const;
  // Joint k is on the path from the base to body b (it moves b).
  bool moves(int k, int b) const;
  const Eigen::VectorXd& armature() const { return armature_; }

 private:
  // Each revolute joint turns about the z axis of its own "motion frame" M, a constant rotation
  // Q of the body frame (Q ẑ = the joint's axis), so that the turn at q is the cheap R_z(q).
  // Frames are chained through M: R_GM = R_GM,parent · A · R_z(q) with A = Q_parentᵀ R_pj Q,
  // origin p = p_parent + R_GM,parent · b with b = Q_parentᵀ p_pj. Prismatic joints have Q = 1
  // and slide along their axis.
  struct Joint {
    int parent = -1;         // the parent body (−1: the base)
    Eigen::Matrix3d A;       // parent's M frame → this joint's M frame at q = 0
    Eigen::Vector3d b;       // the joint origin in the parent's M frame
    Eigen::Matrix3d Q;       // body frame → M frame (R_GB = R_GM Qᵀ)
    Eigen::Vector3d axis_M;  // the axis in the M frame (ẑ when revolute)
    bool prismatic = false;
    double mass = 0.0;
    Eigen::Vector3d com_M;                // centre of mass, M frame
    Eigen::Matrix3d inertia_about_com_M;  // central inertia, M frame
  };
  std::vector<Joint> joints_;
  Eigen::VectorXd armature_;
  Eigen::Vector3d gravity_;
};

// What KinematicTree's queries compute, and the q they computed it at.
struct TreeWorkspace {
  explicit TreeWorkspace(int dof = 0);
  bool have_q = false;
  Eigen::VectorXd q;
  std::vector<Eigen::Matrix3d> R;  // rotations of the bodies' motion frames M, world from M
  std::vector<Eigen::Vector3d> p;  // body origins in world
  std::vector<Motion> S;           // world joint screws
  std::vector<SpatialInertia> I;   // world spatial inertias at the origin
  // Scratch of the articulated-body algorithm.
  std::vector<Motion> v, c, pA, U, a, f;
  std::vector<SpatialInertia> IA;
  std::vector<double> D, u;
};

}  // namespace ecpd::model
