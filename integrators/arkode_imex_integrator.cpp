// SUNDIALS ARKODE's ARKStep as an IMEX method behind Integrator
// (integrators/sundials_integrators.h).
#include <arkode/arkode_arkstep.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "integrators/sundials_integrators.h"
#include "integrators/sundials_support.h"

namespace ecpd::integrators {
namespace {

constexpr long kMaxStepsPerAdvance = 100000;  // per ARKStepEvolve call, as for ERKStep
// Kennedy & Carpenter's ARK4(3)7L[2]SA₁ pair (2019): an explicit table and an L-stable,
// stiffly accurate ESDIRK sharing the abscissae. Chosen by measurement over ARKODE's IMEX
// pairs on hw-adaptive-gradual's first 6 s (right-hand sides: ARK4(3)7L 180,183, ARK3(2)4L
// 303,350, ARK4(3)6L 359,678, ARK5(4)8L 383,842, ARK5(4)8Lb 418,450; ERK 692,978). Set by
// name so that ARKODE's default cannot change it.
constexpr ARKODE_DIRKTableID kImplicitTable = ARKODE_ARK437L2SA_DIRK_7_3_4;
constexpr ARKODE_ERKTableID kExplicitTable = ARKODE_ARK437L2SA_ERK_7_3_4;
// The stage predictor: ARKODE's "maximum order" interpolant of the last step (1) instead of
// the trivial one (0). Measured there: nonlinear convergence failures 1948 → 1, the same steps.
constexpr int kPredictor = 1;

int stiffJacobianCallback(double t, N_Vector y, N_Vector, SUNMatrix jacobian, void* user_data,
                          N_Vector, N_Vector, N_Vector) {
  auto* state = static_cast<detail::CallbackState*>(user_data);
  if (state->pending) return -1;
  try {
    SUNMatZero(jacobian);
    state->system->stiffJacobian(t, N_VGetArrayPointer(y), SM_DATA_D(jacobian));
    return 0;
  } catch (...) {
    state->pending = std::current_exception();
    return -1;
  }
}

class ArkodeImexIntegrator final : public detail::SundialsIntegrator {
 public:
  ArkodeImexIntegrator(OdeSystem& system, const Tolerances& tol)
      : SundialsIntegrator(Method::ArkodeImex, system), system_(system) {
    void* mem =
        ARKStepCreate(detail::explicitRhsCallback, detail::stiffRhsCallback, 0.0, y(), context());
    if (!mem) throw IntegrationFailure(name() + ": ARKStepCreate failed");
    setMem(mem);
    detail::check(ARKStepSetErrHandlerFn(mem, detail::errorHandler, callbacks()),
                  "ARKStepSetErrHandlerFn", name());
    detail::check(ARKStepSetUserData(mem, callbacks()), "ARKStepSetUserData", name());
    detail::check(ARKStepSetTableNum(mem, kImplicitTable, kExplicitTable), "ARKStepSetTableNum",
                  name());
    detail::check(ARKStepSetPredictorMethod(mem, kPredictor), "ARKStepSetPredictorMethod", name());
    detail::check(ARKStepSStolerances(mem, tol.rtol, tol.atol), "ARKStepSStolerances", name());
    detail::check(ARKStepSetMaxNumSteps(mem, kMaxStepsPerAdvance), "ARKStepSetMaxNumSteps", name());
    matrix_ = SUNDenseMatrix(size(), size(), context());
    if (!matrix_) throw IntegrationFailure(name() + ": SUNDenseMatrix failed");
    linear_solver_ = SUNLinSol_Dense(y(), matrix_, context());
    if (!linear_solver_) throw IntegrationFailure(name() + ": SUNLinSol_Dense failed");
    detail::check(ARKStepSetLinearSolver(mem, linear_solver_, matrix_), "ARKStepSetLinearSolver",
                  name());
    detail::check(ARKStepSetJacFn(mem, stiffJacobianCallback), "ARKStepSetJacFn", name());
    if (eventCount() > 0) {
      detail::check(ARKStepRootInit(mem, eventCount(), detail::rootCallback), "ARKStepRootInit",
                    name());
      detail::check(ARKStepSetNoInactiveRootWarn(mem), "ARKStepSetNoInactiveRootWarn", name());
    }
  }

  ~ArkodeImexIntegrator() override {
    void* mem = this->mem();
    ARKStepFree(&mem);
    if (linear_solver_) SUNLinSolFree(linear_solver_);
    if (matrix_) SUNMatDestroy(matrix_);
  }

 private:
  int setStopTime(double t) override { return ARKStepSetStopTime(mem(), t); }
  int evolve(double t_end, double* t_reached) override {
    return ARKStepEvolve(mem(), t_end, y(), t_reached, ARK_NORMAL);
  }
  int rootInfo(int* roots) override { return ARKStepGetRootInfo(mem(), roots); }
  const char* flagName(int flag) const override { return ARKStepGetReturnFlagName(flag); }
  bool isRootReturn(int flag) const override { return flag == ARK_ROOT_RETURN; }

  // The system fixes its split for the segment first. After a jump, ARKStepReset keeps the
  // step size (as ERKStep's); a cold start re-initialises everything, counters included.
  void reinit(double t0, Start start) override {
    system_.beginStiffSegment(t0, N_VGetArrayPointer(y()));
    if (start == Start::AfterJump) {
      detail::check(ARKStepReset(mem(), t0, y()), "ARKStepReset", name());
      return;
    }
    keepCounters();
    detail::check(
        ARKStepReInit(mem(), detail::explicitRhsCallback, detail::stiffRhsCallback, t0, y()),
        "ARKStepReInit", name());
  }

  // rhs_evaluations counts the calls of f (one per evaluation of f_E); the cheap stiff part's
  // own evaluations (Newton iterations) are not in it.
  Statistics counters() const override {
    Statistics s;
    long steps = 0, nfe = 0, nfi = 0, etf = 0, ncf = 0;
    ARKStepGetNumSteps(mem(), &steps);
    ARKStepGetNumRhsEvals(mem(), &nfe, &nfi);
    ARKStepGetNumErrTestFails(mem(), &etf);
    ARKStepGetNumNonlinSolvConvFails(mem(), &ncf);
    s.steps = steps;
    s.rhs_evaluations = nfe;
    s.error_test_failures = etf;
    s.solver_failures = ncf;
    return s;
  }

  OdeSystem& system_;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
};

}  // namespace

std::unique_ptr<Integrator> makeArkodeImexIntegrator(OdeSystem& system,
                                                     const Tolerances& tolerances) {
  return std::make_unique<ArkodeImexIntegrator>(system, tolerances);
}

}  // namespace ecpd::integrators
