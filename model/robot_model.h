#pragma once
// A Chain as a Simbody multibody system, and every dynamics query ecpd needs from it.
// Simbody stays behind this header (pimpl): only model/*.cpp include it.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "model/chain.h"
#include "model/dynamics.h"

namespace ecpd::model {

// A force fixed to a point of a link: the point in the link's body frame (see
// pointOnBody), the force in world axes (N).
struct PointForce {
  int body = -1;  // chain body index (LinkPlacement::body); -1, the base, takes no effect
  Eigen::Vector3d point_in_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();
};

class RobotModel : public Dynamics {
 public:
  // Throws InputError when the chain cannot be a valid plant (e.g. a singular mass matrix).
  explicit RobotModel(Chain chain);
  ~RobotModel() override;
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  const Chain& chain() const { return chain_; }
  int dof() const override { return chain_.dof(); }

  // Every query includes the joints' armature A (ChainJoint::armature): M is Simbody's calcM
  // + diag(A), T adds ½ Σ A_i q̇_i², forward dynamics solves with M + A. c, G and ∂M/∂q do not
  // change (A is constant).
  // --- the Dynamics interface (M: Simbody's calcM; G: −Jᵀ(m g); T: spatial algebra) ---------
  Eigen::MatrixXd massMatrix(const Eigen::VectorXd& q) const override;
  Eigen::VectorXd gravity(const Eigen::VectorXd& q) const override;
  double kineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const override;
  // One pass of Simbody's position kinematics for both: T = ½ Σ v_bᵀ I_b v_b with the body
  // velocities v_b = Σ_{k≤b} S_k q̇_k, and G by Newton–Euler at q̇ = 0.
  void gravityAndKineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               Eigen::VectorXd& G, double& T) const override;

  // --- the rest of the rigid-body dynamics ------------------------------------------------
  // c(q, q̇) = C(q, q̇) q̇: Coriolis and centrifugal torques, from Simbody's inverse dynamics.
  Eigen::VectorXd coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  // ∂M/∂q_k for k = 0..n−1, from spatial-vector algebra on Simbody's kinematics (exact, not
  // finite differences): M_ij = S_iᵀ I^c_max(i,j) S_j with S the world-frame joint screws and
  // I^c the composite spatial inertias.
  std::vector<Eigen::MatrixXd> massMatrixPartials(const Eigen::VectorXd& q) const;
  // Ṁ = Σ_k ∂M/∂q_k q̇_k.
  Eigen::MatrixXd massMatrixDerivative(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  // The Christoffel-consistent C(q, q̇) (thesis eq. 2.5 form):
  //   C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i,
  // the choice for which Ṁ − 2C is skew symmetric (thesis section 2.1.2).
  Eigen::MatrixXd coriolisMatrix(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  // q̈ from joint torques τ at (q, q̇), with gravity and the given point forces, by the
  // articulated-body algorithm (model/kinematic_tree.h), armature included.
  Eigen::VectorXd forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& tau,
                                  const std::vector<PointForce>& forces = {}) const;
  // The same into qdd (resized to dof() if needed): no allocation once qdd has its size.
  void forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       const Eigen::VectorXd& tau, const std::vector<PointForce>& forces,
                       Eigen::VectorXd& qdd) const;
  // The joint torques equivalent to point forces, Σ J_pᵀ f (N·m).
  Eigen::VectorXd generalizedForce(const Eigen::VectorXd& q,
                                   const std::vector<PointForce>& forces) const;
  // A link's point expressed in its body's frame, and that body (for PointForce).
  PointForce pointOnBody(const std::string& link, const Eigen::Vector3d& point_in_link) const;
  // The 3×n Jacobian of a point fixed on a link (point in the link frame, m): world velocity
  // of the point = J q̇; a world force f there is worth τ = Jᵀ f at the joints.
  Eigen::MatrixXd pointJacobian(const Eigen::VectorXd& q, const std::string& link,
                                const Eigen::Vector3d& point_in_link) const;
  // The point's world position (m).
  Eigen::Vector3d pointPosition(const Eigen::VectorXd& q, const std::string& link,
                                const Eigen::Vector3d& point_in_link) const;

  // The armature per joint (kg·m²), whether any is non-zero, and its kinetic energy ½ q̇ᵀ A q̇.
  const Eigen::VectorXd& armature() const;
  bool hasArmature() const;
  double armatureEnergy(const Eigen::VectorXd& qd) const;
  // The robot's effective mass at a point of a link along a world direction u (normalized
  // here), m_R = 1/(uᵀ J M⁻¹ Jᵀ u) with M including the armature (kg; ISO/TS 15066 Annex A's
  // m_R). Infinite where the point cannot move along u.
  double effectiveMass(const Eigen::VectorXd& q, const std::string& link,
                       const Eigen::Vector3d& point_in_link,
                       const Eigen::Vector3d& direction) const;

  // A joint vector the user gave: throws InputError unless v has dof() finite entries; `what`
  // names it ("--q", "initial.q").
  void checkJointVector(const Eigen::VectorXd& v, const char* what) const;

  struct Impl;  // the Simbody system (model/simbody_system.h)
  Impl& impl() const { return *impl_; }

 private:
  // A state the queries are asked about: a wrong length is the caller's input error, a
  // non-finite entry a numerical failure (a run that diverged), NumericalError (exit 3).
  void checkState(const Eigen::VectorXd& v, const char* what) const;

  Chain chain_;
  std::unique_ptr<Impl> impl_;
};

// Loads a URDF chain and builds its model (the usual entry point).
struct ChainOptions;
std::unique_ptr<RobotModel> loadRobotModel(const std::string& urdf_path,
                                           const ChainOptions& options);

}  // namespace ecpd::model
