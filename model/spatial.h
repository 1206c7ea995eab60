#pragma once
// Spatial-vector algebra (Featherstone, "Rigid Body Dynamics Algorithms", ch. 2), angular
// part first, all quantities at the world origin in world axes. Used for ∂M/∂q, which
// Simbody does not provide; Simbody supplies the kinematics.
#include <Eigen/Core>
#include <vector>

namespace ecpd::model {

using Motion = Eigen::Matrix<double, 6, 1>;          // [ω; v at the world origin]
using SpatialInertia = Eigen::Matrix<double, 6, 6>;  // maps a Motion to a momentum

// The unit screw of a revolute joint with unit axis a through point p, and of a prismatic one.
Motion revoluteScrew(const Eigen::Vector3d& a, const Eigen::Vector3d& p);
Motion prismaticScrew(const Eigen::Vector3d& a);
// Mass m with centre of mass c and central inertia Ic (both in world axes).
SpatialInertia spatialInertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic);
// Motion cross product v× (so that d/dt of a screw carried by a body moving at v is v× S),
// and its force dual v×* = −(v×)ᵀ.
Eigen::Matrix<double, 6, 6> motionCross(const Motion& v);
Eigen::Matrix<double, 6, 6> forceCross(const Motion& v);
// The same products applied to a vector, without forming the matrices: v× m and v×* f.
Motion crossMotion(const Motion& v, const Motion& m);
Motion crossForce(const Motion& v, const Motion& f);

// ∂M/∂q_k (k = 0..n−1) of a serial chain whose joint k moves bodies k..n−1, given the joint
// screws S_k and body inertias I_b at the current q. With I^c_k = Σ_{b≥k} I_b,
//   M_ij = S_iᵀ I^c_m S_j,  m = max(i, j),
//   ∂S_i/∂q_k = S_k× S_i for k < i (joint i's axis rides on the bodies before it), else 0,
//   ∂I^c_m/∂q_k = S_k×* I^c_l − I^c_l S_k×, l = max(m, k) (only bodies moved by joint k turn).
std::vector<Eigen::MatrixXd> massMatrixPartialsOfSerialChain(
    const std::vector<Motion>& screws, const std::vector<SpatialInertia>& bodies);
// M of the rigid bodies alone by the composite-rigid-body algorithm: M_ij = S_iᵀ I^c_max(i,j) S_j.
Eigen::MatrixXd massMatrixOfSerialChain(const std::vector<Motion>& screws,
                                        const std::vector<SpatialInertia>& bodies);

// The bias torques c(q, q̇) + G(q) of a serial chain by the recursive Newton–Euler algorithm
// (Featherstone §5.3) at q̈ = 0, with gravity as an acceleration of the base: outward,
// v_i = v_{i−1} + S_i q̇_i and a_i = a_{i−1} + v_i× S_i q̇_i (a_base = [0; −g]); inward,
// f_i = I_i a_i + v_i×* I_i v_i accumulated from the tip, τ_i = S_iᵀ f_i.
// External spatial forces f_ext,i ([moment about the world origin; force]) are subtracted in
// the inward pass (empty: none).
Eigen::VectorXd biasTorquesOfSerialChain(const std::vector<Motion>& screws,
                                         const std::vector<SpatialInertia>& bodies,
                                         const Eigen::VectorXd& qd, const Eigen::Vector3d& gravity,
                                         const std::vector<Motion>& external = {});
// τ_k = S_kᵀ Σ_{i ≥ k} f_ext,i: joint torques equivalent to external spatial forces.
Eigen::VectorXd jointTorquesOfSpatialForces(const std::vector<Motion>& screws,
                                            const std::vector<Motion>& external);

// T = ½ Σ_b v_bᵀ I_b v_b with v_b = Σ_{k ≤ b} S_k q̇_k (J).
double kineticEnergyOfSerialChain(const std::vector<Motion>& screws,
                                  const std::vector<SpatialInertia>& bodies,
                                  const Eigen::VectorXd& qd);

// The Christoffel-consistent Coriolis matrix from the partials ∂M/∂q_i:
//   C_kj = Σ_i Γ_kji q̇_i,  Γ_kji = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k)
// (Christoffel symbols of the first kind). With it Ṁ − 2C is skew symmetric.
Eigen::MatrixXd christoffelCoriolisMatrix(const std::vector<Eigen::MatrixXd>& dM_dq,
                                          const Eigen::VectorXd& qd);

}  // namespace ecpd::model
