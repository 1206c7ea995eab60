#pragma once
// A Chain as a robot model, and every dynamics query ecpd needs from it. Simbody stays behind
// this header (pimpl): only model/*.cpp and the Simbody integrators include it.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "model/chain.h"
#include "model/dynamics.h"
#include "model/kinematic_tree.h"
#include "model/spatial.h"

namespace ecpd::model {

// A force fixed to a point of a link: the point in the link's body frame (see
// pointOnBody), the force in world axes (N).
struct PointForce {
  int body = -1;  // chain body index (LinkPlacement::body); -1, the base, takes no effect
  Eigen::Vector3d point_in_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();
};

// Forces a plant feels at (t, q, q̇) beyond gravity, added into joint torques τ and point
// forces: what Simbody's own integrators are given to realize the system to Acceleration.
using AppliedForces =
    std::function<void(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       Eigen::VectorXd& tau, std::vector<PointForce>& forces)>;

// A robot as ecpd models it, in the manner of Pinocchio's Model/Data: the RobotModel is
// immutable once built — the chain, its recursive-algorithm tree, the armature — and may be
// shared by every scenario and thread that uses it (model/model_cache.h builds one per URDF);
// a RobotWorkspace holds what a query computes (the tree's scratch, a Simbody system and
// state), one per thread, and asks the questions.
class RobotModel {
 public:
  // Throws InputError when the chain cannot be a valid plant (e.g. a singular mass matrix).
  explicit RobotModel(Chain chain);
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  const Chain& chain() const { return chain_; }
  int dof() const { return chain_.dof(); }
  const KinematicTree& tree() const { return tree_; }

  // The armature per joint (kg·m²), whether any is non-zero, and its kinetic energy ½ q̇ᵀ A q̇.
  const Eigen::VectorXd& armature() const { return tree_.armature(); }
  bool hasArmature() const { return has_armature_; }
  double armatureEnergy(const Eigen::VectorXd& qd) const;

  // A link's point expressed in its body's frame, and that body (for PointForce).
  PointForce pointOnBody(const std::string& link, const Eigen::Vector3d& point_in_link) const;
  // A joint vector the user gave: throws InputError unless v has dof() finite entries; `what`
  // names it ("--q", "initial.q").
  void checkJointVector(const Eigen::VectorXd& v, const char* what) const;
  // A state the queries are asked about: a wrong length is the caller's input error, a
  // non-finite entry a numerical failure (a run that diverged), NumericalError (exit 3).
  void checkState(const Eigen::VectorXd& v, const char* what) const;

 private:
  Chain chain_;
  KinematicTree tree_;
  bool has_armature_ = false;
};

// The per-thread half: scratch space for one thread's queries on a RobotModel, which must
// outlive it. The queries write into the workspace, so they are not const and a workspace is
// never shared between threads; any number of workspaces may share one model.
class RobotWorkspace : public Dynamics {
 public:
  explicit RobotWorkspace(const RobotModel& model);
  ~RobotWorkspace() override;
  RobotWorkspace(const RobotWorkspace&) = delete;
  RobotWorkspace& operator=(const RobotWorkspace&) = delete;

  const RobotModel& model() const { return model_; }
  const Chain& chain() const { return model_.chain(); }
  int dof() const override { return model_.dof(); }

  // Every query includes the joints' armature A (ChainJoint::armature): M is Simbody's calcM
  // + diag(A), T adds ½ Σ A_i q̇_i², forward dynamics solves with M + A. c, G and ∂M/∂q do not
  // change (A is constant).
  // --- the Dynamics interface (M: Simbody's calcM; G and T: model/kinematic_tree.h) --------
  Eigen::MatrixXd massMatrix(const Eigen::VectorXd& q) override;
  Eigen::VectorXd gravity(const Eigen::VectorXd& q) override;
  double kineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override;
  // One position-kinematics pass for both: T = ½ Σ v_bᵀ I_b v_b with the body velocities
  // v_b = Σ_{k≤b} S_k q̇_k, and G by Newton–Euler at q̇ = 0.
  void gravityAndKineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               Eigen::VectorXd& G, double& T) override;
  // G alone into G, the same bits as gravityAndKineticEnergy's (the power budget at every
  // right-hand side needs no T).
  void gravityInto(const Eigen::VectorXd& q, Eigen::VectorXd& G);

  // --- the rest of the rigid-body dynamics ------------------------------------------------
  // c(q, q̇) = C(q, q̇) q̇: Coriolis and centrifugal torques, from Simbody's inverse dynamics.
  Eigen::VectorXd coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  // ∂M/∂q_k for k = 0..n−1, from spatial-vector algebra on the tree's kinematics (exact, not
  // finite differences): M_ij = S_iᵀ I^c_max(i,j) S_j with S the world-frame joint screws and
  // I^c the composite spatial inertias.
  std::vector<Eigen::MatrixXd> massMatrixPartials(const Eigen::VectorXd& q);
  // Ṁ = Σ_k ∂M/∂q_k q̇_k.
  Eigen::MatrixXd massMatrixDerivative(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  // The Christoffel-consistent C(q, q̇) (thesis eq. 2.5 form):
  //   C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i,
  // the choice for which Ṁ − 2C is skew symmetric (thesis section 2.1.2).
  Eigen::MatrixXd coriolisMatrix(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  // q̈ from joint torques τ at (q, q̇), with gravity and the given point forces, by the
  // articulated-body algorithm (model/kinematic_tree.h), armature included.
  Eigen::VectorXd forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& tau,
                                  const std::vector<PointForce>& forces = {});
  // The same into qdd (resized to dof() if needed): no allocation once qdd has its size.
  void forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       const Eigen::VectorXd& tau, const std::vector<PointForce>& forces,
                       Eigen::VectorXd& qdd);
  // The joint torques equivalent to point forces, Σ J_pᵀ f (N·m).
  Eigen::VectorXd generalizedForce(const Eigen::VectorXd& q, const std::vector<PointForce>& forces);
  // The 3×n Jacobian of a point fixed on a link (point in the link frame, m): world velocity
  // of the point = J q̇; a world force f there is worth τ = Jᵀ f at the joints.
  Eigen::MatrixXd pointJacobian(const Eigen::VectorXd& q, const std::string& link,
                                const Eigen::Vector3d& point_in_link);
  // The point's world position (m).
  Eigen::Vector3d pointPosition(const Eigen::VectorXd& q, const std::string& link,
                                const Eigen::Vector3d& point_in_link);
  // The robot's effective mass at a point of a link along a world direction u (normalized
  // here), m_R = 1/(uᵀ J M⁻¹ Jᵀ u) with M including the armature (kg; ISO/TS 15066 Annex A's
  // m_R). Infinite where the point cannot move along u.
  double effectiveMass(const Eigen::VectorXd& q, const std::string& link,
                       const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& direction);

  // The workspace's own Simbody system and state (model/simbody_system.h), built on first
  // use: Simbody's System keeps mutable statistics that every realize() bumps, so a System
  // is never shared between threads (ARCHITECTURE.md, pitfalls).
  struct Simbody;
  Simbody& simbody();

 private:
  void externalSpatialForces(const Eigen::VectorXd& q, const std::vector<PointForce>& forces);

  const RobotModel& model_;
  TreeWorkspace tree_ws_;
  std::vector<Motion> external_;  // point forces as spatial forces per body (scratch)
  std::unique_ptr<Simbody> simbody_;
};

// Loads a URDF chain and builds its model (not shared: model/model_cache.h shares).
struct ChainOptions;
std::shared_ptr<const RobotModel> loadRobotModel(const std::string& urdf_path,
                                                 const ChainOptions& options);

}  // namespace ecpd::model
