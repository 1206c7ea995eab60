#include "integrators/second_order_newton.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <stdexcept>

namespace ecpd::integrators {

struct SecondOrderNewtonSolver::Lu {
  explicit Lu(int n) : A_vq(n, n), K(n, n), lu(n), r(n), x(n) {}
  Eigen::MatrixXd A_vq;  // kept for the right-hand side's b_v − A_vq b_q
  Eigen::MatrixXd K;     // A_vv + γ A_vq
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd r, x;  // the solve's workspace
};

SecondOrderNewtonSolver::SecondOrderNewtonSolver(int size, int n) : size_(size), n_(n) {
  if (n < 1 || 2 * n > size)
    throw std::logic_error(fmt::format(
        "SecondOrderNewtonSolver: {} positions do not fit a state of size {}", n, size));
  lu_ = std::make_unique<Lu>(n);
}

SecondOrderNewtonSolver::~SecondOrderNewtonSolver() = default;

namespace {
// The entry the structure fixes at (row, col), or false where it leaves it free (the velocity
// rows' position and velocity columns).
bool fixedEntry(int row, int col, int n, double gamma, double& value) {
  const bool q_row = row < n, v_row = row >= n && row < 2 * n;
  if (v_row) {
    value = 0.0;
    return col >= 2 * n;
  }
  if (q_row && col >= n && col < 2 * n) {
    value = col - n == row ? -gamma : 0.0;
    return true;
  }
  value = row == col ? 1.0 : 0.0;  // the position rows' I and the quadratures' I
  return true;
}
}  // namespace

// Every fixed entry at once (fixedEntry's, column by column, without a branch per entry): the
// check runs at every factorisation, so it must cost little beside the LU.
bool SecondOrderNewtonSolver::hasStructure(const double* A) const {
  const int n = n_, m = size_;
  bool mismatch = false;
  for (int col = 0; col < m; ++col) {
    const double* c = A + static_cast<std::size_t>(col) * m;
    if (col < 2 * n) {
      const double diagonal = col < n ? 1.0 : -gamma_;  // the position rows' I or −γI
      const int k = col < n ? col : col - n;
      for (int row = 0; row < n; ++row) mismatch |= c[row] != (row == k ? diagonal : 0.0);
      for (int row = 2 * n; row < m; ++row) mismatch |= c[row] != 0.0;
    } else {
      for (int row = 0; row < m; ++row) mismatch |= c[row] != (row == col ? 1.0 : 0.0);
    }
  }
  return !mismatch;
}

bool SecondOrderNewtonSolver::factor(const double* A) {
  const auto at = [&](int row, int col) { return A[static_cast<std::size_t>(col) * size_ + row]; };
  gamma_ = -at(0, n_);
  if (!hasStructure(A)) {
    for (int col = 0; col < size_; ++col)
      for (int row = 0; row < size_; ++row) {
        double expected = 0.0;
        if (fixedEntry(row, col, n_, gamma_, expected) && at(row, col) != expected)
          throw std::logic_error(fmt::format(
              "SecondOrderNewtonSolver: the Newton matrix is not I - gamma J with J = [[0, I, 0], "
              "[X, Y, 0], [0, 0, 0]] ({} positions): A({}, {}) = {} where that structure has {} "
              "(gamma = {})",
              n_, row, col, at(row, col), expected, gamma_));
      }
  }
  Lu& w = *lu_;
  for (int col = 0; col < n_; ++col)
    for (int row = 0; row < n_; ++row) {
      w.A_vq(row, col) = at(n_ + row, col);
      w.K(row, col) = at(n_ + row, n_ + col) + gamma_ * w.A_vq(row, col);
    }
  w.lu.compute(w.K);
  // An exact zero pivot, as the dense LU reports one: K singular, the step is retried smaller.
  return (w.lu.matrixLU().diagonal().array() != 0.0).all();
}

void SecondOrderNewtonSolver::solve(double* b) {
  Lu& w = *lu_;
  const Eigen::Map<const Eigen::VectorXd> b_q(b, n_);
  w.r = Eigen::Map<const Eigen::VectorXd>(b + n_, n_);
  w.r.noalias() -= w.A_vq * b_q;
  w.x = w.lu.solve(w.r);
  for (int i = 0; i < n_; ++i) {
    b[n_ + i] = w.x[i];
    b[i] += gamma_ * w.x[i];
  }
  // x_w = b_w: the quadratures' rows are the identity.
}

}  // namespace ecpd::integrators
