#include "model/kinematic_tree.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace ecpd::model {

namespace {
// A rotation taking ẑ to the unit vector a (the shortest one; a half turn about x for −ẑ).
Eigen::Matrix3d rotationTakingZTo(const Eigen::Vector3d& a) {
  if (a.z() < -1.0 + 1e-12)
    return Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), a).toRotationMatrix();
}

// The world spatial inertia at the origin of mass m with centre c and central inertia Ic (world
// axes): [Ic + m(|c|² 1 − c cᵀ), m c×; m c×ᵀ, m 1] (model/spatial.h's spatialInertia, unrolled).
void spatialInertiaInto(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic,
                        SpatialInertia& I) {
  Eigen::Matrix3d cx;
  cx << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  I.topLeftCorner<3, 3>() = Ic - m * (c * c.transpose());
  I.topLeftCorner<3, 3>().diagonal().array() += m * c.squaredNorm();
  I.topRightCorner<3, 3>() = m * cx;
  I.bottomLeftCorner<3, 3>() = -m * cx;
  I.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
}
}  // namespace

KinematicTree::KinematicTree(const Chain& chain) {
  const int n = chain.dof();
  joints_.resize(n);
  armature_.resize(n);
  for (int k = 0; k < n; ++k) {
    const ChainJoint& cj = chain.joints[k];
    if (cj.parent_body >= k)
      throw std::logic_error("KinematicTree: joint " + cj.name + " comes before its parent body");
    Joint& j = joints_[k];
    j.parent = cj.parent_body;
    j.prismatic = cj.type == JointType::Prismatic;
    const Eigen::Vector3d axis = cj.axis.normalized();
    j.Q = j.prismatic ? Eigen::Matrix3d::Identity() : rotationTakingZTo(axis);
    j.axis_M = j.prismatic ? axis : Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d Q_parent =
        j.parent < 0 ? Eigen::Matrix3d::Identity() : joints_[j.parent].Q;
    j.A = Q_parent.transpose() * cj.X_parentbody_joint.linear() * j.Q;
    j.b = Q_parent.transpose() * cj.X_parentbody_joint.translation();
    const MassProperties& mp = chain.bodies[k].mass;
    j.mass = mp.mass;
    j.com_M = j.Q.transpose() * mp.com;
    j.inertia_about_com_M = j.Q.transpose() * mp.inertia_about_com * j.Q;
    armature_[k] = cj.armature;
  }
  gravity_ = chain.gravity;
}

TreeWorkspace::TreeWorkspace(int n)
    : q(Eigen::VectorXd::Zero(n)),
      R(n),
      p(n),
      S(n),
      I(n),
      v(n),
      c(n),
      pA(n),
      U(n),
      a(n),
      f(n),
      IA(n),
      D(n),
      u(n) {}

bool KinematicTree::moves(int k, int b) const {
  for (; b >= 0; b = joints_[b].parent)
    if (b == k) return true;
  return false;
}

void KinematicTree::kinematics(const double* q, TreeWorkspace& ws) const {
  const int n = dof();
  if (ws.have_q && Eigen::Map<const Eigen::VectorXd>(q, n) == ws.q) return;
  if (static_cast<int>(ws.S.size()) != n) ws = TreeWorkspace(n);
  for (int k = 0; k < n; ++k) {
    const Joint& j = joints_[k];
    Eigen::Matrix3d& R = ws.R[k];
    Eigen::Vector3d& p = ws.p[k];
    if (j.parent < 0) {
      R = j.A;
      p = j.b;
    } else {
      R.noalias() = ws.R[j.parent] * j.A;
      p = ws.p[j.parent];
      p.noalias() += ws.R[j.parent] * j.b;
    }
    if (j.prismatic) {
      const Eigen::Vector3d a = R * j.axis_M;
      p += a * q[k];
      ws.S[k] = prismaticScrew(a);
    } else {
      ws.S[k] = revoluteScrew(R.col(2), p);  // before the turn: R_z(q) leaves ẑ where it is
      const double c = std::cos(q[k]), s = std::sin(q[k]);
      const Eigen::Vector3d x = R.col(0), y = R.col(1);
      R.col(0) = c * x + s * y;
      R.col(1) = c * y - s * x;
    }
    spatialInertiaInto(j.mass, p + R * j.com_M, R * j.inertia_about_com_M * R.transpose(), ws.I[k]);
  }
  ws.q = Eigen::Map<const Eigen::VectorXd>(q, n);
  ws.have_q = true;
}

void KinematicTree::forwardDynamics(const double* q, const double* qd, const double* tau,
                                    const Motion* external, TreeWorkspace& ws, double* qdd) const {
  kinematics(q, ws);
  const int n = dof();
  // Outward: body velocities v_k, the velocity-product accelerations c_k = v_k × S_k q̇_k (the
  // axis is carried by the parent, Ṡ_k = v_parent × S_k = v_k × S_k), and the bias forces
  // p_k = v_k ×* I_k v_k − f_ext,k.
  for (int k = 0; k < n; ++k) {
    const int par = joints_[k].parent;
    const Motion vJ = ws.S[k] * qd[k];
    ws.v[k] = par < 0 ? vJ : Motion(ws.v[par] + vJ);
    ws.c[k] = crossMotion(ws.v[k], vJ);
    ws.IA[k] = ws.I[k];
    ws.pA[k] = crossForce(ws.v[k], ws.I[k] * ws.v[k]);
    if (external) ws.pA[k] -= external[k];
  }
  // Inward: articulated inertias I^A_k and bias forces p^A_k, each body handing its parent what
  // remains of it once its own joint is free to move (Featherstone eqs. 7.34–7.37).
  for (int k = n - 1; k >= 0; --k) {
    ws.U[k] = ws.IA[k] * ws.S[k];
    ws.D[k] = ws.S[k].dot(ws.U[k]) + armature_[k];
    ws.u[k] = tau[k] - ws.S[k].dot(ws.pA[k]);
    const int par = joints_[k].parent;
    if (par < 0) continue;
    const SpatialInertia Ia = ws.IA[k] - ws.U[k] * ws.U[k].transpose() / ws.D[k];
    ws.IA[par] += Ia;
    ws.pA[par] += ws.pA[k] + Ia * ws.c[k] + ws.U[k] * (ws.u[k] / ws.D[k]);
  }
  // Outward: accelerations, from the base's a_g = [0; −g] (gravity as an upward acceleration
  // of the base).
  Motion a_base;
  a_base << Eigen::Vector3d::Zero(), -gravity_;
  for (int k = 0; k < n; ++k) {
    const int par = joints_[k].parent;
    const Motion a_in = (par < 0 ? a_base : ws.a[par]) + ws.c[k];
    qdd[k] = (ws.u[k] - ws.U[k].dot(a_in)) / ws.D[k];
    ws.a[k] = a_in + ws.S[k] * qdd[k];
  }
}

void KinematicTree::gravityAndKineticEnergy(const double* q, const double* qd, TreeWorkspace& ws,
                                            double* G, double* T) const {
  kinematics(q, ws);
  const int n = dof();
  if (G) {
    Motion a_g;
    a_g << Eigen::Vector3d::Zero(), -gravity_;
    for (int k = 0; k < n; ++k) ws.f[k] = ws.I[k] * a_g;
    for (int k = n - 1; k >= 0; --k) {
      G[k] = ws.S[k].dot(ws.f[k]);
      if (joints_[k].parent >= 0) ws.f[joints_[k].parent] += ws.f[k];
    }
  }
  if (T) {
    double twice = 0.0;
    for (int k = 0; k < n; ++k) {
      const int par = joints_[k].parent;
      ws.v[k] = ws.S[k] * qd[k];
      if (par >= 0) ws.v[k] += ws.v[par];
      twice += ws.v[k].dot(ws.I[k] * ws.v[k]) + armature_[k] * qd[k] * qd[k];
    }
    *T = 0.5 * twice;
  }
}

void KinematicTree::jointTorques(const double* q, const Motion* external, TreeWorkspace& ws,
                                 double* tau) const {
  kinematics(q, ws);
  const int n = dof();
  for (int k = 0; k < n; ++k) ws.f[k] = external[k];
  for (int k = n - 1; k >= 0; --k) {
    tau[k] = ws.S[k].dot(ws.f[k]);
    if (joints_[k].parent >= 0) ws.f[joints_[k].parent] += ws.f[k];
  }
}

Eigen::Vector3d KinematicTree::pointInWorld(const double* q, int body, const Eigen::Vector3d& point,
                                            TreeWorkspace& ws) const {
  if (body < 0) return point;
  kinematics(q, ws);
  return ws.p[body] + ws.R[body] * (joints_[body].Q.transpose() * point);
}

}  // namespace ecpd::model
