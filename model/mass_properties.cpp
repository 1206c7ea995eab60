#include "model/mass_properties.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

namespace ecpd::model {
namespace {

Eigen::Matrix3d secondMoment(const Eigen::Matrix3d& inertia) {
  return 0.5 * inertia.trace() * Eigen::Matrix3d::Identity() - inertia;
}

// I = Σ_i m_i (|r_i|² 1 − r_i r_iᵀ) for a point mass m at offset r.
Eigen::Matrix3d pointInertia(double mass, const Eigen::Vector3d& r) {
  return mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

}  // namespace

MassProperties MassProperties::expressedIn(const Eigen::Isometry3d& X_A_this) const {
  MassProperties out;
  out.mass = mass;
  out.com = X_A_this * com;
  const Eigen::Matrix3d R = X_A_this.linear();
  out.inertia_about_com = R * inertia_about_com * R.transpose();
  return out;
}

Eigen::Matrix3d MassProperties::inertiaAboutOrigin() const {
  return inertia_about_com + pointInertia(mass, com);
}

MassProperties combine(const MassProperties& a, const MassProperties& b) {
  MassProperties out;
  out.mass = a.mass + b.mass;
  if (out.mass > 0.0) out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  out.inertia_about_com = a.inertia_about_com + pointInertia(a.mass, a.com - out.com) +
                          b.inertia_about_com + pointInertia(b.mass, b.com - out.com);
  return out;
}

InertiaValidity checkCentralInertia(const Eigen::Matrix3d& inertia) {
  const double scale = std::max(inertia.cwiseAbs().maxCoeff(), 1e-300);
  if ((inertia - inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    return {false, "inertia matrix is not symmetric"};
  if (inertia.isZero(0.0)) return {true, ""};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(inertia);
  const Eigen::Vector3d moments = principal.eigenvalues();  // ascending
  // Rounding in the published 6-digit data is far above 1e-12; what this rejects is real.
  const double tol = 1e-12 * moments.cwiseAbs().maxCoeff();
  std::ostringstream why;
  if (moments(0) < -tol) {
    why << "a principal moment of inertia is negative (" << moments(0) << " kg·m²)";
    return {false, why.str()};
  }
  if (moments(2) > moments(0) + moments(1) + tol) {
    why << "principal moments " << moments(0) << ", " << moments(1) << ", " << moments(2)
        << " kg·m² violate the triangle inequality (" << moments(2) << " > " << moments(0) << " + "
        << moments(1) << ")";
    return {false, why.str()};
  }
  return {true, ""};
}

Eigen::Matrix3d repairCentralInertia(const Eigen::Matrix3d& inertia) {
  const Eigen::Matrix3d symmetric = 0.5 * (inertia + inertia.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(secondMoment(symmetric));
  const Eigen::Vector3d clamped = eig.eigenvalues().cwiseMax(0.0);
  const Eigen::Matrix3d sigma =
      eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose();
  return sigma.trace() * Eigen::Matrix3d::Identity() - sigma;
}

}  // namespace ecpd::model
