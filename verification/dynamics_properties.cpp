#include "verification/dynamics_properties.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace ecpd::verification {
namespace {
double ratio(double num, double den) { return den > 0.0 ? num / den : (num > 0.0 ? 1.0 : 0.0); }
}  // namespace

double symmetryResidual(const Eigen::MatrixXd& M) {
  return ratio((M - M.transpose()).norm(), M.norm());
}

double smallestEigenvalue(const Eigen::MatrixXd& M) {
  const Eigen::MatrixXd sym = 0.5 * (M + M.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

double skewSymmetryResidual(const Eigen::MatrixXd& Mdot, const Eigen::MatrixXd& C) {
  const Eigen::MatrixXd N = Mdot - 2.0 * C;
  return ratio((N + N.transpose()).norm(), Mdot.norm() + 2.0 * C.norm());
}

double coriolisResidual(const Eigen::MatrixXd& C, const Eigen::VectorXd& qd,
                        const Eigen::VectorXd& c) {
  const Eigen::VectorXd Cqd = C * qd;
  return ratio((Cqd - c).norm(), std::max(Cqd.norm(), c.norm()));
}

double relativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return ratio((a - b).norm(), std::max(a.norm(), b.norm()));
}

}  // namespace ecpd::verification
