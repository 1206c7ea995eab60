#include "integrators/integrator.h"

#include <array>
#include <cmath>
#include <utility>

#include "common/errors.h"
#include "integrators/rk4_integrator.h"
#include "integrators/sundials_integrators.h"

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
  switch (method) {  // each integrator's constructor refuses an empty system
    case Method::CvodeBdf:
    case Method::CvodeAdams:
      checkTolerances(method, tolerances);
      return makeCvodeIntegrator(method, system, tolerances);
    case Method::ArkodeErk:
      checkTolerances(method, tolerances);
      return makeArkodeIntegrator(system, tolerances);
    case Method::Rk4: return std::make_unique<Rk4Integrator>(system, fixed_step);
    case Method::SimbodyRkm:
    case Method::SimbodyCpodes:
      throw std::invalid_argument(toString(method) +
                                  " integrates the plant's Simbody system, not an OdeSystem: "
                                  "the plant makes it");
  }
  throw std::invalid_argument("makeOdeIntegrator: not a Method (" +
                              std::to_string(static_cast<int>(method)) + ")");
}

Integrator::Integrator(Method method, int size) : method_(method), size_(size) {
  if (size <= 0) throw std::invalid_argument(toString(method) + ": empty system");
}

void Integrator::start(double t0, const std::vector<double>& y0, Start how) {
  if (static_cast<int>(y0.size()) != size_)
    throw std::invalid_argument(toString(method_) + ": reset with " + std::to_string(y0.size()) +
                                " values for a system of size " + std::to_string(size_));
  if (!std::isfinite(t0))
    throw std::invalid_argument(toString(method_) + ": reset at t = " + std::to_string(t0));
  ready_ = false;
  doReset(t0, y0, how);
  t_ = t0;
  y_ = y0;
  ready_ = true;
  ++restarts_;
}

void Integrator::reset(double t0, const std::vector<double>& y0) { start(t0, y0, Start::Cold); }

void Integrator::restartAfterJump(double t0, const std::vector<double>& y0) {
  start(t0, y0, ready_ ? Start::AfterJump : Start::Cold);
}

std::vector<double> Integrator::advanceTo(double t_end, std::vector<EventCrossing>* crossings,
                                          double smooth_until) {
  if (!ready_) throw std::logic_error(toString(method_) + ": advanceTo before reset");
  if (!std::isfinite(t_end) || t_end < t_)
    throw std::invalid_argument(toString(method_) + ": advanceTo(" + std::to_string(t_end) +
                                ") is before the current time " + std::to_string(t_));
  if (!(smooth_until >= t_end))
    throw std::invalid_argument(toString(method_) + ": advanceTo(" + std::to_string(t_end) +
                                ") with the right-hand side smooth only until " +
                                std::to_string(smooth_until));
  if (t_end == t_) return y_;
  ready_ = false;  // until the method returns: a failure leaves it to be reset
  std::vector<double> y = doAdvance(t_, t_end, smooth_until, crossings);
  if (static_cast<int>(y.size()) != size_)
    throw std::logic_error(toString(method_) + ": advance returned a state of the wrong size");
  y_ = std::move(y);
  t_ = t_end;
  ready_ = true;
  return y_;
}

Statistics Integrator::statistics() const {
  Statistics s = doStatistics();
  s.restarts = restarts_;
  return s;
}

}  // namespace ecpd::integrators
