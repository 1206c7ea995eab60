#include "integrators/arkode_integrator.h"

#include <arkode/arkode_erkstep.h>

#include <cmath>
#include <stdexcept>

#include "integrators/call_checks.h"
#include "integrators/sundials_support.h"

namespace ecpd::integrators {

namespace {
constexpr long kMaxStepsPerAdvance = 100000;  // per ERKStepEvolve call, as for CVODE
// ARKODE's default explicit table of this order: Zonneveld 5(3)4 (ERKSTEP_DEFAULT_4). Set
// explicitly so that a change of ARKODE's default order does not change ecpd's results.
constexpr int kOrder = 4;
// ARKODE ERKStep's calls for detail::advance.
struct ErkStepApi {
  static int setStopTime(void* mem, double t) { return ERKStepSetStopTime(mem, t); }
  static int evolve(void* mem, double t_end, N_Vector y, double* t) { return ERKStepEvolve(mem, t_end, y, t, ARK_NORMAL); }
  static int rootInfo(void* mem, int* roots) { return ERKStepGetRootInfo(mem, roots); }
  static const char* flagName(int flag) { return ERKStepGetReturnFlagName(flag); }
  static constexpr int kRootReturn = ARK_ROOT_RETURN;
  static constexpr const char* kEvolve = "ERKStepEvolve";
  static constexpr const char* kSetStopTime = "ERKStepSetStopTime";
  static constexpr const char* kRootInfo = "ERKStepGetRootInfo";
};

}  // namespace

struct ArkodeIntegrator::Impl {
  std::string name = toString(Method::ArkodeErk);
  OdeSystem& system;
  int n;
  int n_events;
  detail::SunContext ctx;  // destroyed last
  detail::NVectorPtr y;
  void* mem = nullptr;
  detail::CallbackState callbacks;
  std::vector<int> roots_found;
  bool started = false;
  bool fresh = false;
  double t = 0.0;
  Statistics done;  // counters of the runs before the last ReInit

  explicit Impl(OdeSystem& s) : system(s), n(s.size()), n_events(s.eventCount()), ctx(name) {
    callbacks.system = &system;
  }
  ~Impl() { ERKStepFree(&mem); }

  void setup(const Tolerances& tol) {
    y = detail::makeSerialVector(n, ctx.get(), name);
    mem = ERKStepCreate(detail::rhsCallback, 0.0, y.get(), ctx.get());
    if (!mem) throw IntegrationFailure(name + ": ERKStepCreate failed");
    detail::check(ERKStepSetErrHandlerFn(mem, detail::errorHandler, &callbacks),
                  "ERKStepSetErrHandlerFn", name);
    detail::check(ERKStepSetUserData(mem, &callbacks), "ERKStepSetUserData", name);
    detail::check(ERKStepSetOrder(mem, kOrder), "ERKStepSetOrder", name);
    detail::check(ERKStepSStolerances(mem, tol.rtol, tol.atol), "ERKStepSStolerances", name);
    detail::check(ERKStepSetMaxNumSteps(mem, kMaxStepsPerAdvance), "ERKStepSetMaxNumSteps",
                  name);
    if (n_events > 0) {
      detail::check(ERKStepRootInit(mem, n_events, detail::rootCallback), "ERKStepRootInit",
                    name);
      detail::check(ERKStepSetNoInactiveRootWarn(mem), "ERKStepSetNoInactiveRootWarn", name);
      roots_found.assign(static_cast<std::size_t>(n_events), 0);
    }
  }

  // Counters since the last (Re)Init, which zeroes them.
  Statistics current() const {
    Statistics s;
    long steps = 0, rhs = 0, etf = 0;
    ERKStepGetNumSteps(mem, &steps);
    ERKStepGetNumRhsEvals(mem, &rhs);
    ERKStepGetNumErrTestFails(mem, &etf);
    s.steps = steps;
    s.rhs_evaluations = rhs;
    s.error_test_failures = etf;
    return s;
  }

  void reinit(double t0) {
    const Statistics s = current();
    done.steps += s.steps;
    done.rhs_evaluations += s.rhs_evaluations;
    done.error_test_failures += s.error_test_failures;
    detail::check(ERKStepReInit(mem, detail::rhsCallback, t0, y.get()), "ERKStepReInit", name);
    t = t0;
    fresh = true;
  }
};

ArkodeIntegrator::ArkodeIntegrator(OdeSystem& system, const Tolerances& tolerances) {
  if (system.size() <= 0) throw std::invalid_argument("ArkodeIntegrator: empty system");
  impl_ = std::make_unique<Impl>(system);
  impl_->setup(tolerances);
}

ArkodeIntegrator::~ArkodeIntegrator() = default;

void ArkodeIntegrator::reset(double t0, const std::vector<double>& y0) { detail::restart(*impl_, t0, y0); }

std::vector<double> ArkodeIntegrator::advanceTo(double t_end, std::vector<EventCrossing>* crossings) {
  return detail::advance<ErkStepApi>(*impl_, t_end, crossings);
}

Statistics ArkodeIntegrator::statistics() const {
  const Impl& s = *impl_;
  Statistics total = s.done;
  if (s.started) {
    const Statistics c = s.current();
    total.steps += c.steps;
    total.rhs_evaluations += c.rhs_evaluations;
    total.error_test_failures += c.error_test_failures;
  }
  return total;
}

}  // namespace ecpd::integrators
