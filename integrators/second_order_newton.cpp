#include "integrators/second_order_newton.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace ecpd::integrators {

SecondOrderMatrix::SecondOrderMatrix(int size, int n)
    : X(Eigen::MatrixXd::Zero(std::max(n, 0), std::max(n, 0))),
      Y(Eigen::MatrixXd::Zero(std::max(n, 0), std::max(n, 0))),
      size_(size),
      n_(n) {
  if (n < 1 || 2 * n > size)
    throw std::logic_error(
        fmt::format("SecondOrderMatrix: {} positions do not fit a state of size {}", n, size));
}

void SecondOrderMatrix::setZero() {
  a = b = d = 0.0;
  X.setZero();
  Y.setZero();
}

namespace {
// The entry J = [[0, I, 0], [X, Y, 0], [0, 0, 0]] fixes at (row, col), or false where it
// leaves it free (X and Y: the velocity rows' position and velocity columns).
bool fixedEntry(int row, int col, int n, double& value) {
  const bool v_row = row >= n && row < 2 * n;
  value = row < n && col == row + n ? 1.0 : 0.0;
  return !(v_row && col < 2 * n);
}
}  // namespace

void SecondOrderMatrix::assignJacobian(const double* J) {
  const auto at = [&](int row, int col) { return J[static_cast<std::size_t>(col) * size_ + row]; };
  for (int col = 0; col < size_; ++col)
    for (int row = 0; row < size_; ++row) {
      double expected = 0.0;
      if (fixedEntry(row, col, n_, expected) && at(row, col) != expected)
        throw std::logic_error(fmt::format(
            "SecondOrderMatrix: the Jacobian is not [[0, I, 0], [X, Y, 0], [0, 0, 0]] ({} "
            "positions): J({}, {}) = {} where that structure has {}",
            n_, row, col, at(row, col), expected));
    }
  a = 0.0;
  b = 1.0;
  d = 0.0;
  for (int col = 0; col < n_; ++col)
    for (int row = 0; row < n_; ++row) {
      X(row, col) = at(n_ + row, col);
      Y(row, col) = at(n_ + row, n_ + col);
    }
}

void SecondOrderMatrix::scaleAddIdentity(double c) {
  a = c * a + 1.0;
  b = c * b;
  d = c * d + 1.0;
  X *= c;
  Y *= c;
  Y.diagonal().array() += 1.0;
}

Eigen::MatrixXd SecondOrderMatrix::dense() const {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(size_, size_);
  A.topLeftCorner(n_, n_).diagonal().setConstant(a);
  A.block(0, n_, n_, n_).diagonal().setConstant(b);
  A.block(n_, 0, n_, n_) = X;
  A.block(n_, n_, n_, n_) = Y;
  A.bottomRightCorner(size_ - 2 * n_, size_ - 2 * n_).diagonal().setConstant(d);
  return A;
}

SecondOrderNewtonSolver::SecondOrderNewtonSolver(int n)
    : n_(n), X_(n, n), K_(n, n), lu_(n), r_(n), x_(n) {}

bool SecondOrderNewtonSolver::factor(const SecondOrderMatrix& A) {
  if (A.positions() != n_)
    throw std::logic_error(
        fmt::format("SecondOrderNewtonSolver: a matrix of {} positions given to a solver of {}",
                    A.positions(), n_));
  a_ = A.a;
  b_ = A.b;
  d_ = A.d;
  quadratures_ = A.size() - 2 * n_;
  if (a_ == 0.0 || (quadratures_ > 0 && d_ == 0.0)) return false;
  X_ = A.X;
  K_ = A.Y - (b_ / a_) * A.X;
  lu_.compute(K_);
  return (lu_.matrixLU().diagonal().array() != 0.0).all();
}

void SecondOrderNewtonSolver::solve(double* rhs) {
  const Eigen::Map<const Eigen::VectorXd> b_q(rhs, n_);
  r_ = Eigen::Map<const Eigen::VectorXd>(rhs + n_, n_);
  r_.noalias() -= (1.0 / a_) * (X_ * b_q);
  x_ = lu_.solve(r_);
  for (int i = 0; i < n_; ++i) {
    rhs[i] = (rhs[i] - b_ * x_[i]) / a_;
    rhs[n_ + i] = x_[i];
  }
  // The quadratures' rows: d I.
  for (double* w = rhs + 2 * n_; w != rhs + 2 * n_ + quadratures_; ++w) *w /= d_;
}

}  // namespace ecpd::integrators
