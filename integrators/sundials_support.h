#pragma once
// Internal to integrators/: what the CVODE and ARKODE wrappers share. Includes SUNDIALS, so
// only the two .cpp files include it; the public headers stay free of SUNDIALS types.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <exception>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "integrators/call_checks.h"
#include "integrators/integrator.h"

namespace ecpd::integrators::detail {

// SUNDIALS 6 objects all hang off a context; it must outlive them, so it is declared first
// in each owner and therefore destroyed last.
class SunContext {
 public:
  explicit SunContext(const std::string& method_name);
  ~SunContext();
  SunContext(const SunContext&) = delete;
  SunContext& operator=(const SunContext&) = delete;
  SUNContext get() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct NVectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
NVectorPtr makeSerialVector(int n, SUNContext ctx, const std::string& method_name);

// Passed as user_data to the C callbacks. C code must not be unwound by a C++ exception, so a
// callback catches whatever the system throws, keeps it here and reports an unrecoverable
// failure (-1); the wrapper rethrows it once the solver has returned.
struct CallbackState {
  OdeSystem* system = nullptr;
  std::exception_ptr pending;
  std::string last_error;  // the solver's last error message, for the IntegrationFailure
};

int rhsCallback(double t, N_Vector y, N_Vector ydot, void* user_data);
int rootCallback(double t, N_Vector y, double* g, void* user_data);
// Keeps the message instead of SUNDIALS's default of printing it to stderr.
void errorHandler(int error_code, const char* module, const char* function, char* msg,
                  void* user_data);

// After a negative flag: rethrows the system's own exception if there is one, otherwise throws
// IntegrationFailure naming the method, the time reached and the flag.
[[noreturn]] void throwFailure(CallbackState& state, const std::string& method_name,
                               const char* call, double t, int flag, const char* flag_name);
// For set-up calls whose failure is a bug or an allocation failure, not the system's.
void check(int flag, const char* call, const std::string& method_name);

void copyIn(const std::vector<double>& y, N_Vector v);
std::vector<double> copyOut(N_Vector v);

// The solvers refuse (…_TOO_CLOSE) a first step over an interval below their time resolution,
// 2·unit roundoff·max(|t0|, |tout|). Such an interval (two event times coinciding within
// roundoff) changes y by |f|·Δt ≈ 1e-16·|t|·|f|: the wrappers restart at t_end instead.
bool belowTimeResolution(double t0, double t_end);

// The restart and the advance loop both wrappers run over their own solver API. `Solver` is
// a wrapper's Impl: mem, y, t, n, fresh, started, done, n_events, roots_found, callbacks,
// name, reinit(t0). `Api` names the solver's calls and return flags:
//   static int setStopTime(void*, double); static int evolve(void*, double, N_Vector, double*);
//   static int rootInfo(void*, int*); static const char* flagName(int);
//   static constexpr int kRootReturn; static constexpr const char* kEvolve, kSetStopTime, kRootInfo.
template <class Solver>
void restart(Solver& s, double t0, const std::vector<double>& y0) {
  requireStateSize(s.name, y0, s.n);
  copyIn(y0, s.y.get());
  s.reinit(t0);
  s.callbacks.pending = nullptr;
  s.callbacks.last_error.clear();
  s.started = true;
  ++s.done.restarts;
}

template <class Api, class Solver>
std::vector<double> advance(Solver& s, double t_end, std::vector<EventCrossing>* crossings) {
  requireAdvance(s.name, s.started, s.t, t_end);
  if (t_end == s.t) return copyOut(s.y.get());
  if (s.fresh && belowTimeResolution(s.t, t_end)) {
    s.reinit(t_end);  // the solver would refuse this first step (…_TOO_CLOSE); y does not change measurably
    return copyOut(s.y.get());
  }
  check(Api::setStopTime(s.mem, t_end), Api::kSetStopTime, s.name);
  for (;;) {
    double t_reached = s.t;
    const int flag = Api::evolve(s.mem, t_end, s.y.get(), &t_reached);
    if (flag < 0) {
      s.t = t_reached;
      throwFailure(s.callbacks, s.name, Api::kEvolve, t_reached, flag, Api::flagName(flag));
    }
    s.fresh = false;
    s.t = t_reached;
    if (flag == Api::kRootReturn) {
      check(Api::rootInfo(s.mem, s.roots_found.data()), Api::kRootInfo, s.name);
      for (int i = 0; i < s.n_events; ++i) {
        const int direction = s.roots_found[static_cast<std::size_t>(i)];
        if (direction != 0 && crossings) crossings->push_back({t_reached, i, direction});
      }
      if (t_reached < t_end) continue;  // a root exactly at t_end ends the advance too
    }
    break;  // the stop time: at t_end
  }
  s.t = t_end;
  return copyOut(s.y.get());
}

}  // namespace ecpd::integrators::detail
