#include "integrators/sundials_support.h"

#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "integrators/second_order_newton.h"

namespace ecpd::integrators::detail {

SunContext::SunContext(const std::string& method_name) {
  if (SUNContext_Create(nullptr, &ctx_) != 0 || ctx_ == nullptr) {
    throw IntegrationFailure(method_name + ": SUNContext_Create failed");
  }
}

SunContext::~SunContext() { SUNContext_Free(&ctx_); }

NVectorPtr makeSerialVector(int n, SUNContext ctx, const std::string& method_name) {
  NVectorPtr v(N_VNew_Serial(n, ctx));
  if (!v) throw IntegrationFailure(method_name + ": N_VNew_Serial failed");
  N_VConst(0.0, v.get());
  return v;
}

int rhsCallback(double t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* state = static_cast<CallbackState*>(user_data);
  // Once the system has thrown, fail every call without calling it again. Needed: measured
  // with SUNDIALS 6.4, CVODE's fixed-point (Adams) iteration treats a failing f as a
  // convergence failure and retries with a smaller step, indefinitely if f fails only beyond
  // some time (100000 tiny steps up to it, 83000 throws); failing every retry ends the step
  // after the maximum number of convergence failures.
  if (state->pending) return -1;
  try {
    state->system->derivative(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
  } catch (...) {
    state->pending = std::current_exception();
    return -1;  // negative: unrecoverable, the solver stops and returns
  }
}

int rootCallback(double t, N_Vector y, double* g, void* user_data) {
  auto* state = static_cast<CallbackState*>(user_data);
  if (state->pending) return -1;
  try {
    state->system->events(t, N_VGetArrayPointer(y), g);
    return 0;
  } catch (...) {
    state->pending = std::current_exception();
    return -1;
  }
}

void errorHandler(int error_code, const char* module, const char* function, char* msg,
                  void* user_data) {
  // Warnings (a positive code, e.g. "t + h = t") come here too. They precede a failure when
  // they matter, so only errors are kept for its message.
  if (error_code >= 0) return;
  auto* state = static_cast<CallbackState*>(user_data);
  state->last_error = std::string(module ? module : "") + "/" + (function ? function : "") + ": " +
                      (msg ? msg : "");
}

void check(int flag, const char* call, const std::string& method_name) {
  if (flag < 0) {
    throw IntegrationFailure(method_name + ": " + call + " failed with flag " +
                             std::to_string(flag));
  }
}

namespace {
struct SecondOrderContent {
  SecondOrderContent(int size, int n, CallbackState* state) : solver(size, n), callbacks(state) {}
  SecondOrderNewtonSolver solver;
  CallbackState* callbacks;
  sunindextype last_flag = 0;
};

SecondOrderContent& content(SUNLinearSolver ls) {
  return *static_cast<SecondOrderContent*>(ls->content);
}

int secondOrderSetup(SUNLinearSolver ls, SUNMatrix A) {
  SecondOrderContent& c = content(ls);
  try {
    c.last_flag = c.solver.factor(SM_DATA_D(A)) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
  } catch (...) {
    c.callbacks->pending = std::current_exception();
    c.last_flag = SUNLS_PACKAGE_FAIL_UNREC;
  }
  return static_cast<int>(c.last_flag);
}

int secondOrderSolve(SUNLinearSolver ls, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  N_VScale(1.0, b, x);
  content(ls).solver.solve(N_VGetArrayPointer(x));
  return SUNLS_SUCCESS;
}

int secondOrderFree(SUNLinearSolver ls) {
  if (!ls) return SUNLS_SUCCESS;
  delete static_cast<SecondOrderContent*>(ls->content);
  ls->content = nullptr;
  SUNLinSolFreeEmpty(ls);
  return SUNLS_SUCCESS;
}

SUNLinearSolver makeSecondOrderSolver(int size, int n, SUNContext ctx, CallbackState* callbacks,
                                      const std::string& method_name) {
  SUNLinearSolver ls = SUNLinSolNewEmpty(ctx);
  if (!ls) throw IntegrationFailure(method_name + ": SUNLinSolNewEmpty failed");
  try {
    ls->content = new SecondOrderContent(size, n, callbacks);
  } catch (...) {
    SUNLinSolFreeEmpty(ls);
    throw;
  }
  ls->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  ls->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  ls->ops->initialize = [](SUNLinearSolver) { return SUNLS_SUCCESS; };
  ls->ops->setup = secondOrderSetup;
  ls->ops->solve = secondOrderSolve;
  ls->ops->lastflag = [](SUNLinearSolver s) { return content(s).last_flag; };
  ls->ops->free = secondOrderFree;
  return ls;
}

// The solvers refuse (…_TOO_CLOSE) a first step over an interval below their time resolution,
// 2·unit roundoff·max(|t0|, |tout|); a factor 2 margin over theirs. Such an interval (two event
// times coinciding within roundoff) changes y by |f|·Δt ≈ 1e-16·|t|·|f|: the wrappers restart at
// t_end instead.
bool belowTimeResolution(double t0, double t_end) {
  const double uround = std::numeric_limits<double>::epsilon();
  return std::abs(t_end - t0) <= 4.0 * uround * std::max(std::abs(t0), std::abs(t_end));
}

std::vector<double> copyOut(N_Vector v) {
  const double* data = N_VGetArrayPointer(v);
  return std::vector<double>(data, data + N_VGetLength(v));
}
}  // namespace

SUNLinearSolver makeLinearSolver(N_Vector y, SUNMatrix A, CallbackState* callbacks,
                                 const std::string& method_name) {
  const OdeSystem& system = *callbacks->system;
  const int n = system.hasJacobian() ? system.secondOrderJacobian() : 0;
  SUNLinearSolver ls = n > 0 ? makeSecondOrderSolver(static_cast<int>(N_VGetLength(y)), n,
                                                     y->sunctx, callbacks, method_name)
                             : SUNLinSol_Dense(y, A, y->sunctx);
  if (!ls) throw IntegrationFailure(method_name + ": SUNLinSol_Dense failed");
  return ls;
}

SundialsIntegrator::SundialsIntegrator(Method method, OdeSystem& system, const SolverCalls& calls)
    : Integrator(method, system.size()),
      name_(toString(method)),
      calls_(calls),
      n_events_(system.eventCount()),
      ctx_(name_) {
  y_ = makeSerialVector(system.size(), ctx_.get(), name_);
  callbacks_.system = &system;
  roots_found_.assign(static_cast<std::size_t>(std::max(0, n_events_)), 0);
}

SundialsIntegrator::~SundialsIntegrator() = default;

void SundialsIntegrator::setUp(const char* prefix, int (*set_user_data)(void*, void*),
                               int (*ss_tolerances)(void*, sunrealtype, sunrealtype),
                               int (*set_max_num_steps)(void*, long), const Tolerances& tol,
                               long max_steps) {
  const std::string p = prefix;
  check(set_user_data(mem_, &callbacks_), (p + "SetUserData").c_str(), name_);
  check(ss_tolerances(mem_, tol.rtol, tol.atol), (p + "SStolerances").c_str(), name_);
  check(set_max_num_steps(mem_, max_steps), (p + "SetMaxNumSteps").c_str(), name_);
}

void SundialsIntegrator::setUpEvents(
    const char* prefix,
    int (*root_init)(void*, int, int (*)(sunrealtype, N_Vector, sunrealtype*, void*)),
    int (*set_no_inactive_root_warn)(void*)) {
  if (n_events_ <= 0) return;
  const std::string p = prefix;
  check(root_init(mem_, n_events_, rootCallback), (p + "RootInit").c_str(), name_);
  check(set_no_inactive_root_warn(mem_), (p + "SetNoInactiveRootWarn").c_str(), name_);
}

void SundialsIntegrator::keepCounters() {
  const Statistics s = counters();
  done_.steps += s.steps;
  done_.rhs_evaluations += s.rhs_evaluations;
  done_.error_test_failures += s.error_test_failures;
  done_.solver_failures += s.solver_failures;
}

Statistics SundialsIntegrator::doStatistics() const {
  Statistics total = done_;
  if (mem_) {
    const Statistics c = counters();
    total.steps += c.steps;
    total.rhs_evaluations += c.rhs_evaluations;
    total.error_test_failures += c.error_test_failures;
    total.solver_failures += c.solver_failures;
  }
  return total;
}

void SundialsIntegrator::doReset(double t0, const std::vector<double>& y0, Start start) {
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y_.get()));
  reinit(t0, start);
  fresh_ = true;
  callbacks_.pending = nullptr;
  callbacks_.last_error.clear();
}

void SundialsIntegrator::fail(const char* call, double t, int flag) {
  if (callbacks_.pending) {
    std::exception_ptr e = callbacks_.pending;
    callbacks_.pending = nullptr;
    std::rethrow_exception(e);
  }
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  const char* flag_name = flagName(flag);
  out << name_ << ": integration failed at t = " << t << " (" << call << " returned "
      << (flag_name ? flag_name : "unknown flag") << ", " << flag << ")";
  if (!callbacks_.last_error.empty()) out << ": " << callbacks_.last_error;
  callbacks_.last_error.clear();
  throw IntegrationFailure(out.str());
}

std::vector<double> SundialsIntegrator::doAdvance(double t, double t_end,
                                                  std::vector<EventCrossing>* crossings) {
  if (fresh_ && belowTimeResolution(t, t_end)) {
    reinit(t_end,
           Start::Cold);  // the solver would refuse this first step; y does not change measurably
    return copyOut(y_.get());
  }
  check(setStopTime(t_end), "set the stop time", name_);
  for (;;) {
    double t_reached = t;
    const int flag = evolve(t_end, &t_reached);
    if (flag < 0) fail("the solver", t_reached, flag);
    fresh_ = false;
    if (isRootReturn(flag)) {
      check(rootInfo(roots_found_.data()), "get the roots found", name_);
      for (int i = 0; i < n_events_; ++i) {
        const int direction = roots_found_[static_cast<std::size_t>(i)];
        if (direction != 0 && crossings) crossings->push_back({t_reached, i, direction});
      }
      if (t_reached < t_end) continue;  // a root exactly at t_end ends the advance too
    }
    break;  // the stop time: at t_end
  }
  return copyOut(y_.get());
}

}  // namespace ecpd::integrators::detail
