#include "integrators/sundials_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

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
  state->last_error = std::string(module ? module : "") + "/" + (function ? function : "") +
                      ": " + (msg ? msg : "");
}

void throwFailure(CallbackState& state, const std::string& method_name, const char* call,
                  double t, int flag, const char* flag_name) {
  if (state.pending) {
    std::exception_ptr e = state.pending;
    state.pending = nullptr;
    std::rethrow_exception(e);
  }
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << method_name << ": integration failed at t = " << t << " (" << call << " returned "
      << (flag_name ? flag_name : "unknown flag") << ", " << flag << ")";
  if (!state.last_error.empty()) out << ": " << state.last_error;
  state.last_error.clear();
  throw IntegrationFailure(out.str());
}

void check(int flag, const char* call, const std::string& method_name) {
  if (flag < 0) {
    throw IntegrationFailure(method_name + ": " + call + " failed with flag " +
                             std::to_string(flag));
  }
}

void copyIn(const std::vector<double>& y, N_Vector v) {
  std::copy(y.begin(), y.end(), N_VGetArrayPointer(v));
}

std::vector<double> copyOut(N_Vector v) {
  const double* data = N_VGetArrayPointer(v);
  return std::vector<double>(data, data + N_VGetLength(v));
}

bool belowTimeResolution(double t0, double t_end) {
  // CVODE and ARKODE use 2·uround·max(|t0|, |tout|); a factor 2 margin over theirs.
  const double uround = std::numeric_limits<double>::epsilon();
  return std::abs(t_end - t0) <= 4.0 * uround * std::max(std::abs(t0), std::abs(t_end));
}

}  // namespace ecpd::integrators::detail
