#pragma once
// What the integrators integrate: dy/dt = f(t, y) with optional event functions g(t, y) whose
// zero crossings are located (root finding). The closed loop's plant implements it; the
// integrators know nothing of robots.
#include <string>
#include <vector>

namespace ecpd::integrators {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  // ydot = f(t, y); arrays of size(). Must not keep the pointers.
  virtual void derivative(double t, const double* y, double* ydot) = 0;
  // Number of event functions (0: no root finding) and their values g_i(t, y).
  virtual int eventCount() const { return 0; }
  virtual void events(double /*t*/, const double* /*y*/, double* /*g*/) {}
  // An approximate Jacobian ∂f/∂y for cvode-bdf's Newton iteration, holding at least the stiff
  // terms (Newton converges on an approximation; the error test keeps the accuracy). Without
  // one (the default) CVODE builds it by difference quotients, size() evaluations of f each.
  virtual bool hasJacobian() const { return false; }
  // Into `jacobian`, size()×size() in column-major order, which the caller has zeroed.
  virtual void jacobian(double /*t*/, const double* /*y*/, double* /*jacobian*/) {}
  // n > 0 where that Jacobian is always J = [[0, I, 0], [X, Y, 0], [0, 0, 0]] for a state
  // (q, v, w) of n positions q, their velocities v = dq/dt and further components w that no
  // derivative depends on: the Newton matrices I − γJ are then solved by an n×n LU
  // (SecondOrderNewtonSolver) instead of a dense size()×size() one. 0 (the default): no such
  // structure. Only asked when hasJacobian().
  virtual int secondOrderJacobian() const { return 0; }
};

// Error control: the local error of each component i is kept below rtol·|y_i| + atol.
struct Tolerances {
  double rtol = 1e-8;
  double atol = 1e-10;
};

// Work done since the integrator was created (summed over restarts).
struct Statistics {
  long steps = 0;                // accepted internal steps
  long rhs_evaluations = 0;      // calls of OdeSystem::derivative
  long error_test_failures = 0;  // rejected steps
  long solver_failures = 0;      // nonlinear-solver convergence failures (implicit methods)
  long restarts = 0;             // calls of reset()
};

// A located zero crossing of event function `index`: direction +1 rising, −1 falling.
struct EventCrossing {
  double t = 0.0;
  int index = 0;
  int direction = 0;
};

}  // namespace ecpd::integrators
