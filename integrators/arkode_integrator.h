#pragma once
// SUNDIALS ARKODE's ERKStep behind Integrator: adaptive explicit Runge–Kutta with ARKODE's
// default order-4 table (Zonneveld 5(3)4, ERKSTEP_DEFAULT_4). For non-stiff systems; no
// Jacobian, no linear algebra. SUNDIALS types stay in the .cpp.
#include <memory>

#include "integrators/integrator.h"

namespace ecpd::integrators {

class ArkodeIntegrator final : public Integrator {
 public:
  // Keeps a reference to `system`, which must outlive it.
  ArkodeIntegrator(OdeSystem& system, const Tolerances& tolerances);
  ~ArkodeIntegrator() override;

  Method method() const override { return Method::ArkodeErk; }
  // ERKStepReInit on the same memory (options and table kept).
  void reset(double t0, const std::vector<double>& y0) override;
  // ARK_NORMAL with the stop time at t_end (nothing is evaluated beyond it). Exceptions as for
  // CvodeIntegrator: the system's own are rethrown unchanged, solver failures throw
  // IntegrationFailure; reset() before advancing again.
  std::vector<double> advanceTo(double t_end, std::vector<EventCrossing>* crossings) override;
  Statistics statistics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ecpd::integrators
