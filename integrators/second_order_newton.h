#pragma once
// The Newton matrices of an implicit method on a second-order system, kept and solved by their
// blocks. The state is y = (q, v, w): n positions, n velocities (dq/dt = v) and size − 2n
// further components (quadratures) that nothing depends on. The approximate Jacobian such a
// system declares (OdeSystem::secondOrderJacobian) is
//   J = [[0, I, 0], [X, Y, 0], [0, 0, 0]]
// and every matrix the methods form from it (CVODE's BDF and ARKStep's implicit stages:
// copies, zeros and A ← cA + I, so A = I − γJ) stays in the family
//   A = [[a I, b I, 0], [X, Y, 0], [0, 0, d I]],
// which SecondOrderMatrix stores as its scalars a, b, d and its n×n blocks X, Y. A x = b is
//   (Y − (b/a) X) x_v = b_v − X b_q / a,  x_q = (b_q − b x_v) / a,  x_w = b_w / d:
// one n×n LU (SecondOrderNewtonSolver) instead of a dense size×size one, and the matrix
// operations cost 2n² instead of size². No SUNDIALS types here; the SUNDIALS matrix and linear
// solver around them are in sundials_support.
#include <Eigen/Dense>

namespace ecpd::integrators {

class SecondOrderMatrix {
 public:
  // size: the whole state's; n: the positions' (1 ≤ n, 2n ≤ size; std::logic_error else).
  SecondOrderMatrix(int size, int n);
  int size() const { return size_; }
  int positions() const { return n_; }

  void setZero();
  // From a dense Jacobian (size×size, column-major): throws std::logic_error naming the first
  // entry that breaks J = [[0, I, 0], [X, Y, 0], [0, 0, 0]] (compared exactly).
  void assignJacobian(const double* J);
  void scaleAddIdentity(double c);  // A ← c A + I
  // The matrix written out (size×size), for comparisons.
  Eigen::MatrixXd dense() const;

  double a = 0.0, b = 0.0, d = 0.0;
  Eigen::MatrixXd X, Y;

 private:
  int size_;
  int n_;
};

class SecondOrderNewtonSolver {
 public:
  explicit SecondOrderNewtonSolver(int n);
  // Factors A (its positions must be n); false when a, d or the n×n block has an exact zero
  // pivot (singular, as the dense LU reports it).
  bool factor(const SecondOrderMatrix& A);
  // Solves A x = rhs in place (rhs, A.size() values, becomes x) with the last matrix factored.
  void solve(double* rhs);

 private:
  int n_;
  int quadratures_ = 0;  // of the matrix factored: its size − 2n
  double a_ = 1.0, b_ = 0.0, d_ = 1.0;
  Eigen::MatrixXd X_, K_;  // X and K = Y − (b/a) X of the matrix factored
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::VectorXd r_, x_;  // the solve's workspace
};

}  // namespace ecpd::integrators
