#pragma once
// SUNDIALS CVODE behind Integrator: BDF with Newton iteration and a dense direct linear solver
// (difference-quotient Jacobian), or Adams–Moulton with fixed-point iteration (no matrix).
// SUNDIALS types stay in the .cpp, so including this header needs no SUNDIALS headers.
#include <memory>

#include "integrators/integrator.h"

namespace ecpd::integrators {

class CvodeIntegrator final : public Integrator {
 public:
  // method: CvodeBdf or CvodeAdams. Keeps a reference to `system`, which must outlive it.
  CvodeIntegrator(Method method, OdeSystem& system, const Tolerances& tolerances);
  ~CvodeIntegrator() override;

  Method method() const override;
  // CVodeReInit on the same solver memory: history and step size are discarded, the
  // allocations and options are kept.
  void reset(double t0, const std::vector<double>& y0) override;
  // CV_NORMAL with the stop time at t_end: no step, and no evaluation of the system, goes
  // beyond t_end, where the closed loop's right-hand side jumps. An exception thrown by the
  // system's derivative() or events() is rethrown unchanged; a solver failure throws
  // IntegrationFailure. After either, reset() before advancing again.
  std::vector<double> advanceTo(double t_end, std::vector<EventCrossing>* crossings) override;
  Statistics statistics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ecpd::integrators
