// SUNDIALS CVODE behind Integrator (integrators/sundials_integrators.h).
#include <cvode/cvode.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <stdexcept>

#include "integrators/sundials_integrators.h"
#include "integrators/sundials_support.h"

namespace ecpd::integrators {
namespace {

// Per call of CVode (that is, per advance, or per stretch between two located roots). The
// closed loop advances by a millisecond; this is generous and still ends a runaway.
constexpr long kMaxStepsPerAdvance = 100000;

class CvodeIntegrator final : public detail::SundialsIntegrator {
 public:
  CvodeIntegrator(Method method, OdeSystem& system, const Tolerances& tol)
      : SundialsIntegrator(method, system,
                           {CVodeSetStopTime, CVode, CV_NORMAL, CVodeGetRootInfo,
                            CVodeGetReturnFlagName, CV_ROOT_RETURN}),
        bdf_(method == Method::CvodeBdf) {
    void* mem = CVodeCreate(bdf_ ? CV_BDF : CV_ADAMS, context());
    if (!mem) throw IntegrationFailure(name() + ": CVodeCreate failed");
    setMem(mem);
    // The error handler first, so that nothing below can print to stderr.
    detail::check(CVodeSetErrHandlerFn(mem, detail::errorHandler, callbacks()),
                  "CVodeSetErrHandlerFn", name());
    // Initialised once at a placeholder state; reset() re-initialises with the real one.
    detail::check(CVodeInit(mem, detail::rhsCallback, 0.0, y()), "CVodeInit", name());
    setUp("CVode", CVodeSetUserData, CVodeSStolerances, CVodeSetMaxNumSteps, tol,
          kMaxStepsPerAdvance);
    if (bdf_) {
      // CVodeInit already attached a Newton solver; it needs a matrix and a linear solver, and
      // the system's Jacobian where it has one (else CVODE's difference-quotient
      // approximation): NewtonLinearAlgebra picks them for the Jacobian's structure.
      newton_ = std::make_unique<detail::NewtonLinearAlgebra>(y(), callbacks(), name());
      detail::check(CVodeSetLinearSolver(mem, newton_->solver, newton_->matrix),
                    "CVodeSetLinearSolver", name());
      if (newton_->jacobian)
        detail::check(CVodeSetJacFn(mem, newton_->jacobian), "CVodeSetJacFn", name());
    } else {
      // Adams for non-stiff systems: functional iteration, no Jacobian (m = 0: no Anderson
      // acceleration).
      nonlinear_solver_ = SUNNonlinSol_FixedPoint(y(), 0, context());
      if (!nonlinear_solver_) throw IntegrationFailure(name() + ": SUNNonlinSol_FixedPoint failed");
      detail::check(CVodeSetNonlinearSolver(mem, nonlinear_solver_), "CVodeSetNonlinearSolver",
                    name());
    }
    setUpEvents("CVode", CVodeRootInit, CVodeSetNoInactiveRootWarn);
  }

  ~CvodeIntegrator() override {
    void* mem = this->mem();
    CVodeFree(&mem);
    newton_.reset();
    if (nonlinear_solver_) SUNNonlinSolFree(nonlinear_solver_);
  }

 private:
  // Multistep: a jump in f invalidates the history, so every restart is a CVodeReInit (which
  // zeroes the counters).
  void reinit(double t0, Start) override {
    keepCounters();
    detail::check(CVodeReInit(mem(), t0, y()), "CVodeReInit", name());
  }

  Statistics counters() const override {
    Statistics s;
    long steps = 0, rhs = 0, rhs_jac = 0, etf = 0, ncf = 0;
    CVodeGetNumSteps(mem(), &steps);
    CVodeGetNumRhsEvals(mem(), &rhs);
    CVodeGetNumErrTestFails(mem(), &etf);
    CVodeGetNumNonlinSolvConvFails(mem(), &ncf);
    // Calls of f made by the difference-quotient Jacobian are counted apart.
    if (bdf_) CVodeGetNumLinRhsEvals(mem(), &rhs_jac);
    s.steps = steps;
    s.rhs_evaluations = rhs + rhs_jac;
    s.error_test_failures = etf;
    s.solver_failures = ncf;
    return s;
  }

  bool bdf_;
  std::unique_ptr<detail::NewtonLinearAlgebra> newton_;
  SUNNonlinearSolver nonlinear_solver_ = nullptr;
};

}  // namespace

std::unique_ptr<Integrator> makeCvodeIntegrator(Method method, OdeSystem& system,
                                                const Tolerances& tolerances) {
  if (method != Method::CvodeBdf && method != Method::CvodeAdams)
    throw std::invalid_argument(
        "makeCvodeIntegrator: method must be cvode-bdf or cvode-adams, not " + toString(method));
  return std::make_unique<CvodeIntegrator>(method, system, tolerances);
}

}  // namespace ecpd::integrators
