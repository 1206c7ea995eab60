// SUNDIALS ARKODE's ERKStep behind Integrator (integrators/sundials_integrators.h).
#include <arkode/arkode_erkstep.h>

#include <cmath>
#include <stdexcept>

#include "integrators/sundials_integrators.h"
#include "integrators/sundials_support.h"

namespace ecpd::integrators {
namespace {

constexpr long kMaxStepsPerAdvance = 100000;  // per ERKStepEvolve call, as for CVODE
// Dormand–Prince 5(4), 7 stages with the last one reused (FSAL). Chosen by measurement over
// ARKODE's explicit tables on the bundled sampled scenarios (bench/closed_loop_bench,
// ARCHITECTURE.md "Performance"); set by name so that ARKODE's default cannot change it.
constexpr ARKODE_ERKTableID kTable = ARKODE_DORMAND_PRINCE_7_4_5;

class ArkodeIntegrator final : public detail::SundialsIntegrator {
 public:
  ArkodeIntegrator(OdeSystem& system, const Tolerances& tol)
      : SundialsIntegrator(Method::ArkodeErk, system,
                           {ERKStepSetStopTime, ERKStepEvolve, ARK_NORMAL, ERKStepGetRootInfo,
                            ERKStepGetReturnFlagName, ARK_ROOT_RETURN}) {
    void* mem = ERKStepCreate(detail::rhsCallback, 0.0, y(), context());
    if (!mem) throw IntegrationFailure(name() + ": ERKStepCreate failed");
    setMem(mem);
    detail::check(ERKStepSetErrHandlerFn(mem, detail::errorHandler, callbacks()),
                  "ERKStepSetErrHandlerFn", name());
    detail::check(ERKStepSetTableNum(mem, kTable), "ERKStepSetTableNum", name());
    setUp("ERKStep", ERKStepSetUserData, ERKStepSStolerances, ERKStepSetMaxNumSteps, tol,
          kMaxStepsPerAdvance);
    setUpEvents("ERKStep", ERKStepRootInit, ERKStepSetNoInactiveRootWarn);
  }

  ~ArkodeIntegrator() override {
    void* mem = this->mem();
    ERKStepFree(&mem);
  }

 private:
  // After a jump, ERKStepReset: the state and time change, the step-size history and the
  // counters stay (a one-step method needs no history of f, and the next step starts at the
  // size the controller last chose instead of a tiny estimated one). A cold start re-initialises
  // everything, counters included.
  void reinit(double t0, Start start) override {
    if (start == Start::AfterJump) {
      detail::check(ERKStepReset(mem(), t0, y()), "ERKStepReset", name());
      return;
    }
    keepCounters();
    detail::check(ERKStepReInit(mem(), detail::rhsCallback, t0, y()), "ERKStepReInit", name());
  }

  Statistics counters() const override {
    Statistics s;
    long steps = 0, rhs = 0, etf = 0;
    ERKStepGetNumSteps(mem(), &steps);
    ERKStepGetNumRhsEvals(mem(), &rhs);
    ERKStepGetNumErrTestFails(mem(), &etf);
    s.steps = steps;
    s.rhs_evaluations = rhs;
    s.error_test_failures = etf;
    return s;
  }
};

}  // namespace

std::unique_ptr<Integrator> makeArkodeIntegrator(OdeSystem& system, const Tolerances& tolerances) {
  return std::make_unique<ArkodeIntegrator>(system, tolerances);
}

}  // namespace ecpd::integrators
