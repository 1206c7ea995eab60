#include "model/spatial.h"

#include <Eigen/Geometry>

namespace ecpd::model {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace

Motion revoluteScrew(const Eigen::Vector3d& a, const Eigen::Vector3d& p) {
  Motion S;
  // The world origin, rigidly carried, moves at ω × (0 − p) = p × a per unit joint rate.
  S << a, p.cross(a);
  return S;
}

Motion prismaticScrew(const Eigen::Vector3d& a) {
  Motion S;
  S << Eigen::Vector3d::Zero(), a;
  return S;
}

SpatialInertia spatialInertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
  const Eigen::Matrix3d cx = skew(c);
  SpatialInertia I;
  I.topLeftCorner<3, 3>() = Ic + m * cx * cx.transpose();
  I.topRightCorner<3, 3>() = m * cx;
  I.bottomLeftCorner<3, 3>() = m * cx.transpose();
  I.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  return I;
}

Eigen::Matrix<double, 6, 6> motionCross(const Motion& v) {
  Eigen::Matrix<double, 6, 6> X = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d wx = skew(v.head<3>());
  X.topLeftCorner<3, 3>() = wx;
  X.bottomLeftCorner<3, 3>() = skew(v.tail<3>());
  X.bottomRightCorner<3, 3>() = wx;
  return X;
}

Eigen::Matrix<double, 6, 6> forceCross(const Motion& v) { return -motionCross(v).transpose(); }

Motion crossMotion(const Motion& v, const Motion& m) {
  const Eigen::Vector3d w = v.head<3>(), u = v.tail<3>();
  Motion out;
  out << w.cross(m.head<3>()), w.cross(m.tail<3>()) + u.cross(m.head<3>());
  return out;
}

Motion crossForce(const Motion& v, const Motion& f) {
  const Eigen::Vector3d w = v.head<3>(), u = v.tail<3>();
  Motion out;
  out << w.cross(f.head<3>()) + u.cross(f.tail<3>()), w.cross(f.tail<3>());
  return out;
}

std::vector<Eigen::MatrixXd> massMatrixPartialsOfSerialChain(
    const std::vector<Motion>& S, const std::vector<SpatialInertia>& bodies) {
  const int n = static_cast<int>(S.size());
  std::vector<SpatialInertia> Ic(n);  // composite inertia of bodies k..n−1
  for (int k = n - 1; k >= 0; --k)
    Ic[k] = bodies[k] + (k + 1 < n ? Ic[k + 1] : SpatialInertia::Zero());

  std::vector<Eigen::MatrixXd> dM(n, Eigen::MatrixXd::Zero(n, n));
  std::vector<SpatialInertia> dIc(n);  // ∂I^c_l/∂q_k for l ≥ k (l < k: that of l = k)
  std::vector<Motion> dS(n);
  for (int k = 0; k < n; ++k) {
    const auto Sk_x = motionCross(S[k]);
    const auto Sk_xstar = forceCross(S[k]);
    for (int l = k; l < n; ++l) dIc[l] = Sk_xstar * Ic[l] - Ic[l] * Sk_x;
    for (int i = 0; i < n; ++i) dS[i] = i > k ? crossMotion(S[k], S[i]) : Motion::Zero();
    for (int j = 0; j < n; ++j) {
      const int m = j;  // rows i ≤ j: max(i, j) = j
      const int l = std::max(m, k);
      const Motion Ic_S = Ic[m] * S[j];
      const Motion dIc_S = dIc[l] * S[j];
      const Motion Ic_dS = Ic[m] * dS[j];
      for (int i = 0; i <= j; ++i) {
        const double value = dS[i].dot(Ic_S) + S[i].dot(dIc_S) + S[i].dot(Ic_dS);
        dM[k](i, j) = value;
        dM[k](j, i) = value;
      }
    }
  }
  return dM;
}

Eigen::MatrixXd massMatrixOfSerialChain(const std::vector<Motion>& S,
                                        const std::vector<SpatialInertia>& bodies) {
  const int n = static_cast<int>(S.size());
  Eigen::MatrixXd M(n, n);
  SpatialInertia Ic = SpatialInertia::Zero();  // composite inertia of bodies j..n−1
  for (int j = n - 1; j >= 0; --j) {
    Ic += bodies[j];
    const Motion F = Ic * S[j];
    for (int i = 0; i <= j; ++i) M(i, j) = M(j, i) = S[i].dot(F);
  }
  return M;
}

Eigen::VectorXd biasTorquesOfSerialChain(const std::vector<Motion>& S,
                                         const std::vector<SpatialInertia>& bodies,
                                         const Eigen::VectorXd& qd, const Eigen::Vector3d& gravity,
                                         const std::vector<Motion>& external) {
  const int n = static_cast<int>(S.size());
  Motion v = Motion::Zero(), a;
  a << Eigen::Vector3d::Zero(), -gravity;
  std::vector<Motion> f(n);
  for (int i = 0; i < n; ++i) {
    v += S[i] * qd[i];
    a += crossMotion(v, S[i]) * qd[i];
    f[i] = bodies[i] * a + crossForce(v, bodies[i] * v);  // I a + v ×* (I v)
    if (!external.empty()) f[i] -= external[i];
  }
  return jointTorquesOfSpatialForces(S, f);  // the inward pass: τ_i = S_iᵀ Σ_{k ≥ i} f_k
}

double kineticEnergyOfSerialChain(const std::vector<Motion>& S,
                                  const std::vector<SpatialInertia>& bodies,
                                  const Eigen::VectorXd& qd) {
  Motion v = Motion::Zero();
  double twice_T = 0.0;
  for (std::size_t i = 0; i < S.size(); ++i) {
    v += S[i] * qd[static_cast<Eigen::Index>(i)];
    twice_T += v.dot(bodies[i] * v);
  }
  return 0.5 * twice_T;
}

Eigen::VectorXd jointTorquesOfSpatialForces(const std::vector<Motion>& S,
                                            const std::vector<Motion>& external) {
  const int n = static_cast<int>(S.size());
  Eigen::VectorXd tau(n);
  Motion total = Motion::Zero();
  for (int i = n - 1; i >= 0; --i) {
    total += external[i];
    tau[i] = S[i].dot(total);
  }
  return tau;
}

Eigen::MatrixXd christoffelCoriolisMatrix(const std::vector<Eigen::MatrixXd>& dM,
                                          const Eigen::VectorXd& qd) {
  const int n = static_cast<int>(qd.size());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        C(k, j) += 0.5 * (dM[i](k, j) + dM[j](k, i) - dM[k](i, j)) * qd[i];
  return C;
}

}  // namespace ecpd::model
