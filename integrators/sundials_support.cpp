#include "integrators/sundials_support.h"

#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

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

namespace {
// What every C callback does around its call of the system: an exception is kept for the
// wrapper to rethrow and reported as an unrecoverable failure (−1: the solver stops and
// returns); once the system has thrown, every later call fails without calling it again.
// Needed: measured with SUNDIALS 6.4, CVODE's fixed-point (Adams) iteration treats a failing f
// as a convergence failure and retries with a smaller step, indefinitely if f fails only beyond
// some time (100000 tiny steps up to it, 83000 throws); failing every retry ends the step after
// the maximum number of convergence failures.
template <class Call>
int guarded(void* user_data, Call&& call) {
  auto* state = static_cast<CallbackState*>(user_data);
  if (state->pending) return -1;
  try {
    call(*state->system);
    return 0;
  } catch (...) {
    state->pending = std::current_exception();
    return -1;
  }
}
}  // namespace

int rhsCallback(double t, N_Vector y, N_Vector ydot, void* user_data) {
  return guarded(user_data, [&](OdeSystem& system) {
    system.derivative(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  });
}

int rootCallback(double t, N_Vector y, double* g, void* user_data) {
  return guarded(user_data, [&](OdeSystem& system) { system.events(t, N_VGetArrayPointer(y), g); });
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
// The SUNMatrix around a SecondOrderMatrix. The SUNDIALS operations CVODE's and ARKStep's
// matrix-based linear solver interfaces call on it: clone (their saved Jacobian), destroy,
// zero, copy, and scale-add-identity (A = I − γJ); the Jacobian callback fills it.
struct SecondOrderMatrixContent {
  SecondOrderMatrixContent(int size, int n) : matrix(size, n) {}
  SecondOrderMatrix matrix;
  std::vector<double> dense_jacobian;  // the system's dense J, before it is taken apart
};

SecondOrderMatrixContent* matrixContent(SUNMatrix A) {
  return static_cast<SecondOrderMatrixContent*>(A->content);
}

SUNMatrix makeSecondOrderMatrix(int size, int n, SUNContext ctx);

int secondOrderMatrixZero(SUNMatrix A) {
  matrixContent(A)->matrix.setZero();
  return 0;
}

bool isSecondOrderMatrix(SUNMatrix A) {
  return A && A->ops && A->ops->zero == secondOrderMatrixZero;
}

SUNMatrix secondOrderMatrixClone(SUNMatrix A) {
  const SecondOrderMatrix& m = matrixContent(A)->matrix;
  try {
    return makeSecondOrderMatrix(m.size(), m.positions(), A->sunctx);
  } catch (...) {
    return nullptr;  // SUNDIALS reports a failed clone as a memory failure
  }
}

void secondOrderMatrixDestroy(SUNMatrix A) {
  if (!A) return;
  delete matrixContent(A);
  A->content = nullptr;
  SUNMatFreeEmpty(A);
}

int secondOrderMatrixCopy(SUNMatrix from, SUNMatrix to) {
  if (!isSecondOrderMatrix(from) || !isSecondOrderMatrix(to)) return SUNMAT_ILL_INPUT;
  matrixContent(to)->matrix = matrixContent(from)->matrix;
  return 0;
}

int secondOrderMatrixScaleAddI(sunrealtype c, SUNMatrix A) {
  matrixContent(A)->matrix.scaleAddIdentity(c);
  return 0;
}

// An empty SUNDIALS object (a SUNMatrix, a SUNLinearSolver) given its own content, or freed
// with `free_empty` if the content cannot be made; null stays null.
template <class Content, class Object, class... Args>
Object withContent(Object empty, void (*free_empty)(Object), Args&&... args) {
  if (!empty) return nullptr;
  try {
    empty->content = new Content(std::forward<Args>(args)...);
  } catch (...) {
    free_empty(empty);
    throw;
  }
  return empty;
}

SUNMatrix makeSecondOrderMatrix(int size, int n, SUNContext ctx) {
  SUNMatrix A =
      withContent<SecondOrderMatrixContent>(SUNMatNewEmpty(ctx), SUNMatFreeEmpty, size, n);
  if (!A) return nullptr;
  A->ops->getid = [](SUNMatrix) { return SUNMATRIX_CUSTOM; };
  A->ops->clone = secondOrderMatrixClone;
  A->ops->destroy = secondOrderMatrixDestroy;
  A->ops->zero = secondOrderMatrixZero;
  A->ops->copy = secondOrderMatrixCopy;
  A->ops->scaleaddi = secondOrderMatrixScaleAddI;
  return A;
}

// The system's Jacobian, dense, into the matrix's blocks (assignJacobian refuses one outside
// the structure: a std::logic_error, kept for the wrapper to rethrow).
int secondOrderJacobianCallback(double t, N_Vector y, N_Vector, SUNMatrix jacobian, void* user_data,
                                N_Vector, N_Vector, N_Vector) {
  return guarded(user_data, [&](OdeSystem& system) {
    SecondOrderMatrixContent& c = *matrixContent(jacobian);
    const auto n = static_cast<std::size_t>(c.matrix.size());
    c.dense_jacobian.assign(n * n, 0.0);
    system.jacobian(t, N_VGetArrayPointer(y), c.dense_jacobian.data());
    c.matrix.assignJacobian(c.dense_jacobian.data());
  });
}

int denseJacobianCallback(double t, N_Vector y, N_Vector, SUNMatrix jacobian, void* user_data,
                          N_Vector, N_Vector, N_Vector) {
  return guarded(user_data, [&](OdeSystem& system) {
    SUNMatZero(jacobian);
    system.jacobian(t, N_VGetArrayPointer(y), SM_DATA_D(jacobian));
  });
}

struct SecondOrderSolverContent {
  SecondOrderSolverContent(int n, CallbackState* state) : solver(n), callbacks(state) {}
  SecondOrderNewtonSolver solver;
  CallbackState* callbacks;
  sunindextype last_flag = 0;
};

SecondOrderSolverContent& solverContent(SUNLinearSolver ls) {
  return *static_cast<SecondOrderSolverContent*>(ls->content);
}

int secondOrderSetup(SUNLinearSolver ls, SUNMatrix A) {
  SecondOrderSolverContent& c = solverContent(ls);
  try {
    if (!isSecondOrderMatrix(A))
      throw std::logic_error(
          "SecondOrderNewtonSolver: given a matrix that is not a SecondOrderMatrix");
    c.last_flag = c.solver.factor(matrixContent(A)->matrix) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
  } catch (...) {
    c.callbacks->pending = std::current_exception();
    c.last_flag = SUNLS_PACKAGE_FAIL_UNREC;
  }
  return static_cast<int>(c.last_flag);
}

int secondOrderSolve(SUNLinearSolver ls, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  N_VScale(1.0, b, x);
  solverContent(ls).solver.solve(N_VGetArrayPointer(x));
  return SUNLS_SUCCESS;
}

int secondOrderFree(SUNLinearSolver ls) {
  if (!ls) return SUNLS_SUCCESS;
  delete static_cast<SecondOrderSolverContent*>(ls->content);
  ls->content = nullptr;
  SUNLinSolFreeEmpty(ls);
  return SUNLS_SUCCESS;
}

SUNLinearSolver makeSecondOrderSolver(int n, SUNContext ctx, CallbackState* callbacks) {
  SUNLinearSolver ls = withContent<SecondOrderSolverContent>(SUNLinSolNewEmpty(ctx),
                                                             SUNLinSolFreeEmpty, n, callbacks);
  if (!ls) return nullptr;
  ls->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  ls->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  ls->ops->initialize = [](SUNLinearSolver) { return SUNLS_SUCCESS; };
  ls->ops->setup = secondOrderSetup;
  ls->ops->solve = secondOrderSolve;
  ls->ops->lastflag = [](SUNLinearSolver s) { return solverContent(s).last_flag; };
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

NewtonLinearAlgebra::NewtonLinearAlgebra(N_Vector y, CallbackState* callbacks,
                                         const std::string& method_name) {
  const OdeSystem& system = *callbacks->system;
  const int size = static_cast<int>(N_VGetLength(y));
  const int n = system.hasJacobian() ? system.secondOrderJacobian() : 0;
  if (n > 0) {
    matrix = makeSecondOrderMatrix(size, n, y->sunctx);
    if (matrix) solver = makeSecondOrderSolver(n, y->sunctx, callbacks);
    jacobian = secondOrderJacobianCallback;
  } else {
    matrix = SUNDenseMatrix(size, size, y->sunctx);
    if (matrix) solver = SUNLinSol_Dense(y, matrix, y->sunctx);
    if (system.hasJacobian()) jacobian = denseJacobianCallback;
  }
  if (!matrix || !solver) {
    if (matrix) SUNMatDestroy(matrix);
    throw IntegrationFailure(method_name + ": the linear solver's set-up failed");
  }
}

NewtonLinearAlgebra::~NewtonLinearAlgebra() {
  SUNLinSolFree(solver);
  SUNMatDestroy(matrix);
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

std::vector<double> SundialsIntegrator::doAdvance(double t, double t_end, double smooth_until,
                                                  std::vector<EventCrossing>* crossings) {
  if (fresh_ && belowTimeResolution(t, t_end)) {
    reinit(t_end,
           Start::Cold);  // the solver would refuse this first step; y does not change measurably
    return copyOut(y_.get());
  }
  // The solver never steps past the stop time; short of it, its normal mode steps past t_end
  // and interpolates y(t_end) (CV_NORMAL, ARK_NORMAL).
  check(setStopTime(smooth_until), "set the stop time", name_);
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
