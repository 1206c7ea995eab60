#include "integrators/cvode_integrator.h"

#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <stdexcept>

#include "integrators/call_checks.h"
#include "integrators/sundials_support.h"

namespace ecpd::integrators {

namespace {
// Per call of CVode (that is, per advance, or per stretch between two located roots). The
// closed loop advances by a millisecond; this is generous and still ends a runaway.
constexpr long kMaxStepsPerAdvance = 100000;
// CVODE's calls for detail::advance.
struct CvodeApi {
  static int setStopTime(void* mem, double t) { return CVodeSetStopTime(mem, t); }
  static int evolve(void* mem, double t_end, N_Vector y, double* t) { return CVode(mem, t_end, y, t, CV_NORMAL); }
  static int rootInfo(void* mem, int* roots) { return CVodeGetRootInfo(mem, roots); }
  static const char* flagName(int flag) { return CVodeGetReturnFlagName(flag); }
  static constexpr int kRootReturn = CV_ROOT_RETURN;
  static constexpr const char* kEvolve = "CVode";
  static constexpr const char* kSetStopTime = "CVodeSetStopTime";
  static constexpr const char* kRootInfo = "CVodeGetRootInfo";
};

}  // namespace

struct CvodeIntegrator::Impl {
  Method method;
  std::string name;
  OdeSystem& system;
  int n;
  int n_events;
  detail::SunContext ctx;  // first member: destroyed after everything that uses it
  detail::NVectorPtr y;
  void* mem = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;
  detail::CallbackState callbacks;
  std::vector<int> roots_found;
  bool started = false;
  bool fresh = false;  // no step taken since the last (re)initialisation
  double t = 0.0;
  Statistics done;     // counters of the solver runs before the last ReInit

  Impl(Method m, OdeSystem& s)
      : method(m), name(toString(m)), system(s), n(s.size()), n_events(s.eventCount()),
        ctx(name) {
    callbacks.system = &system;
  }

  ~Impl() {
    CVodeFree(&mem);
    if (linear_solver) SUNLinSolFree(linear_solver);
    if (matrix) SUNMatDestroy(matrix);
    if (nonlinear_solver) SUNNonlinSolFree(nonlinear_solver);
  }

  void setup(const Tolerances& tol) {
    y = detail::makeSerialVector(n, ctx.get(), name);
    mem = CVodeCreate(method == Method::CvodeBdf ? CV_BDF : CV_ADAMS, ctx.get());
    if (!mem) throw IntegrationFailure(name + ": CVodeCreate failed");
    // The error handler first, so that nothing below can print to stderr.
    detail::check(CVodeSetErrHandlerFn(mem, detail::errorHandler, &callbacks),
                  "CVodeSetErrHandlerFn", name);
    // Initialised once at a placeholder state; reset() re-initialises with the real one.
    detail::check(CVodeInit(mem, detail::rhsCallback, 0.0, y.get()), "CVodeInit", name);
    detail::check(CVodeSetUserData(mem, &callbacks), "CVodeSetUserData", name);
    detail::check(CVodeSStolerances(mem, tol.rtol, tol.atol), "CVodeSStolerances", name);
    detail::check(CVodeSetMaxNumSteps(mem, kMaxStepsPerAdvance), "CVodeSetMaxNumSteps", name);
    if (method == Method::CvodeBdf) {
      // CVodeInit already attached a Newton solver; it needs the dense linear solver. No
      // Jacobian function is set, so CVODE uses its difference-quotient approximation.
      matrix = SUNDenseMatrix(n, n, ctx.get());
      if (!matrix) throw IntegrationFailure(name + ": SUNDenseMatrix failed");
      linear_solver = SUNLinSol_Dense(y.get(), matrix, ctx.get());
      if (!linear_solver) throw IntegrationFailure(name + ": SUNLinSol_Dense failed");
      detail::check(CVodeSetLinearSolver(mem, linear_solver, matrix), "CVodeSetLinearSolver",
                    name);
    } else {
      // Adams for non-stiff systems: functional iteration, no Jacobian (m = 0: no Anderson
      // acceleration).
      nonlinear_solver = SUNNonlinSol_FixedPoint(y.get(), 0, ctx.get());
      if (!nonlinear_solver) throw IntegrationFailure(name + ": SUNNonlinSol_FixedPoint failed");
      detail::check(CVodeSetNonlinearSolver(mem, nonlinear_solver), "CVodeSetNonlinearSolver",
                    name);
    }
    if (n_events > 0) {
      // Root functions persist across CVodeReInit.
      detail::check(CVodeRootInit(mem, n_events, detail::rootCallback), "CVodeRootInit", name);
      // An event function that is exactly 0 at a restart point is expected (a contact that
      // just closed), not worth a warning.
      detail::check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn", name);
      roots_found.assign(static_cast<std::size_t>(n_events), 0);
    }
  }

  // The solver's counters since its last (Re)Init; CVodeReInit zeroes them.
  Statistics current() const {
    Statistics s;
    long steps = 0, rhs = 0, rhs_jac = 0, etf = 0, ncf = 0;
    CVodeGetNumSteps(mem, &steps);
    CVodeGetNumRhsEvals(mem, &rhs);
    CVodeGetNumErrTestFails(mem, &etf);
    CVodeGetNumNonlinSolvConvFails(mem, &ncf);
    if (method == Method::CvodeBdf) {
      // Calls of f made by the difference-quotient Jacobian are counted apart.
      CVodeGetNumLinRhsEvals(mem, &rhs_jac);
    }
    s.steps = steps;
    s.rhs_evaluations = rhs + rhs_jac;
    s.error_test_failures = etf;
    s.solver_failures = ncf;
    return s;
  }

  void accumulate() {
    const Statistics s = current();
    done.steps += s.steps;
    done.rhs_evaluations += s.rhs_evaluations;
    done.error_test_failures += s.error_test_failures;
    done.solver_failures += s.solver_failures;
  }

  void reinit(double t0) {
    accumulate();
    detail::check(CVodeReInit(mem, t0, y.get()), "CVodeReInit", name);
    t = t0;
    fresh = true;
  }
};

CvodeIntegrator::CvodeIntegrator(Method method, OdeSystem& system,
                                 const Tolerances& tolerances) {
  if (method != Method::CvodeBdf && method != Method::CvodeAdams) {
    throw std::invalid_argument("CvodeIntegrator: method must be cvode-bdf or cvode-adams, not " +
                                toString(method));
  }
  if (system.size() <= 0) throw std::invalid_argument("CvodeIntegrator: empty system");
  impl_ = std::make_unique<Impl>(method, system);
  impl_->setup(tolerances);
}

CvodeIntegrator::~CvodeIntegrator() = default;

Method CvodeIntegrator::method() const { return impl_->method; }

void CvodeIntegrator::reset(double t0, const std::vector<double>& y0) { detail::restart(*impl_, t0, y0); }

std::vector<double> CvodeIntegrator::advanceTo(double t_end, std::vector<EventCrossing>* crossings) {
  return detail::advance<CvodeApi>(*impl_, t_end, crossings);
}

Statistics CvodeIntegrator::statistics() const {
  const Impl& s = *impl_;
  Statistics total = s.done;
  if (s.started) {
    const Statistics c = s.current();
    total.steps += c.steps;
    total.rhs_evaluations += c.rhs_evaluations;
    total.error_test_failures += c.error_test_failures;
    total.solver_failures += c.solver_failures;
  }
  return total;
}

}  // namespace ecpd::integrators
