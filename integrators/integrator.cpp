#include "integrators/integrator.h"
#include "integrators/call_checks.h"

#include <array>
#include <cmath>
#include <utility>

#include "integrators/arkode_integrator.h"
#include "integrators/cvode_integrator.h"
#include "integrators/rk4_integrator.h"
#include "common/errors.h"

namespace ecpd::integrators {

namespace {
// The one table of names: toString, methodFromString and the error message all read it.
constexpr std::array<std::pair<Method, const char*>, 6> kNames{{
    {Method::CvodeBdf, "cvode-bdf"},
    {Method::CvodeAdams, "cvode-adams"},
    {Method::ArkodeErk, "arkode-erk"},
    {Method::SimbodyRkm, "simbody-rkm"},
    {Method::SimbodyCpodes, "simbody-cpodes"},
    {Method::Rk4, "rk4"},
}};

void checkTolerances(Method method, const Tolerances& t) {
  const bool ok = std::isfinite(t.rtol) && std::isfinite(t.atol) && t.rtol >= 0.0 &&
                  t.atol >= 0.0 && (t.rtol > 0.0 || t.atol > 0.0);
  if (!ok) {
    throw std::invalid_argument(toString(method) + ": tolerances must be finite, >= 0 and " +
                                "not both 0 (rtol " + std::to_string(t.rtol) + ", atol " +
                                std::to_string(t.atol) + ")");
  }
}
}  // namespace

std::string toString(Method method) {
  for (const auto& [m, name] : kNames) {
    if (m == method) return name;
  }
  throw std::invalid_argument("toString: not a Method (" +
                              std::to_string(static_cast<int>(method)) + ")");
}

Method methodFromString(const std::string& name) {
  std::string valid;
  for (const auto& [m, n] : kNames) {
    if (name == n) return m;
    valid += (valid.empty() ? "" : ", ") + std::string(n);
  }
  throw InputError("unknown integration method '" + name + "'; expected one of: " + valid);
}

bool isErrorControlled(Method method) { return method != Method::Rk4; }

std::unique_ptr<Integrator> makeOdeIntegrator(Method method, OdeSystem& system,
                                              const Tolerances& tolerances, double fixed_step) {
  switch (method) {
    case Method::CvodeBdf:
    case Method::CvodeAdams:
      checkTolerances(method, tolerances);
      return std::make_unique<CvodeIntegrator>(method, system, tolerances);
    case Method::ArkodeErk:
      checkTolerances(method, tolerances);
      return std::make_unique<ArkodeIntegrator>(system, tolerances);
    case Method::Rk4:
      return std::make_unique<Rk4Integrator>(system, fixed_step);
    case Method::SimbodyRkm:
    case Method::SimbodyCpodes:
      throw std::invalid_argument(toString(method) +
                                  " integrates the plant's Simbody system, not an OdeSystem: "
                                  "the plant makes it");
  }
  throw std::invalid_argument("makeOdeIntegrator: not a Method (" +
                              std::to_string(static_cast<int>(method)) + ")");
}

}  // namespace ecpd::integrators

namespace ecpd::integrators::detail {

void requireStateSize(const std::string& method, const std::vector<double>& y0, int size) {
  if (static_cast<int>(y0.size()) != size)
    throw std::invalid_argument(method + ": reset with " + std::to_string(y0.size()) +
                                " values for a system of size " + std::to_string(size));
}

void requireAdvance(const std::string& method, bool started, double t, double t_end) {
  if (!started) throw std::logic_error(method + ": advanceTo before reset");
  if (!std::isfinite(t_end) || t_end < t)
    throw std::invalid_argument(method + ": advanceTo(" + std::to_string(t_end) +
                                ") is before the current time " + std::to_string(t));
}

}  // namespace ecpd::integrators::detail
