#pragma once
// Numerical checks of the structural properties of robot dynamics (thesis section 2.1.2),
// each a dimensionless residual: 0 when the property holds exactly, O(1) when it is broken.
// Used by the tests and, along trajectories, by the verification properties
// (skew_symmetry, coriolis_consistency, mass_matrix_pd).
#include <Eigen/Core>

namespace ecpd::verification {

// ‖M − Mᵀ‖ / ‖M‖ (Frobenius).
double symmetryResidual(const Eigen::MatrixXd& M);
// The smallest eigenvalue of the symmetric part of M (kg·m²); > 0 for positive definite.
double smallestEigenvalue(const Eigen::MatrixXd& M);

// Ṁ − 2C skew symmetric: with N = Ṁ − 2C, ‖N + Nᵀ‖ / (‖Ṁ‖ + 2‖C‖).
double skewSymmetryResidual(const Eigen::MatrixXd& Mdot, const Eigen::MatrixXd& C);

// C(q, q̇) q̇ against the Coriolis vector c from inverse dynamics:
// ‖C q̇ − c‖ / max(‖C q̇‖, ‖c‖); 0 when both vanish.
double coriolisResidual(const Eigen::MatrixXd& C, const Eigen::VectorXd& qd,
                        const Eigen::VectorXd& c);

// ‖a − b‖ / max(‖a‖, ‖b‖), 0 when both vanish (Frobenius for matrices).
double relativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace ecpd::verification
