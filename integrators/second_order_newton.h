#pragma once
// The Newton matrix of an implicit method on a second-order system, solved by its velocity
// block. The state is y = (q, v, w): n positions, n velocities (dq/dt = v) and size − 2n
// further components (quadratures) that nothing depends on. The approximate Jacobian such a
// system declares (OdeSystem::secondOrderJacobian) is
//   J = [[0, I, 0], [X, Y, 0], [0, 0, 0]]
// so the matrix the methods form, A = I − γJ (CVODE's BDF, ARKStep's implicit stages), is
//   A = [[I, −γI, 0], [A_vq, A_vv, 0], [0, 0, I]].
// With γ read off A_qv, A x = b is x_v = K⁻¹ (b_v − A_vq b_q) with K = A_vv + γ A_vq (n×n),
// x_q = b_q + γ x_v and x_w = b_w: one n×n LU instead of a dense size×size one.
// No SUNDIALS types here; the SUNDIALS linear solver around it is in sundials_support.
#include <memory>
#include <string>

namespace ecpd::integrators {

class SecondOrderNewtonSolver {
 public:
  // size: the whole state's; n: the positions' (2n ≤ size, n ≥ 1).
  SecondOrderNewtonSolver(int size, int n);
  ~SecondOrderNewtonSolver();
  SecondOrderNewtonSolver(const SecondOrderNewtonSolver&) = delete;
  SecondOrderNewtonSolver& operator=(const SecondOrderNewtonSolver&) = delete;

  // Factors A (size×size, column-major); false when K has an exact zero pivot (singular, as
  // the dense LU reports it). Throws std::logic_error naming the first entry that breaks the
  // structure above, compared exactly: A = I − γJ forms its 0, 1 and −γ entries without
  // rounding.
  bool factor(const double* A);
  // Solves A x = b in place (b becomes x) with the last matrix factored.
  void solve(double* b);
  double gamma() const { return gamma_; }

 private:
  bool hasStructure(const double* A) const;
  struct Lu;
  int size_;
  int n_;
  double gamma_ = 0.0;
  std::unique_ptr<Lu> lu_;
};

}  // namespace ecpd::integrators
