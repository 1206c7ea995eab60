#pragma once
// One interface over every integration method ecpd offers. The closed loop restarts the
// integrator at each control tick and disturbance switch (the zero-order-held torque makes
// the right-hand side discontinuous there) and asks it to advance exactly to the next one.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "integrators/ode.h"
#include "common/errors.h"

namespace ecpd::integrators {

enum class Method {
  CvodeBdf,     // SUNDIALS CVODE, variable-order BDF with Newton iteration, dense linear solver
  CvodeAdams,   // SUNDIALS CVODE, variable-order Adams–Moulton with fixed-point iteration
  ArkodeErk,    // SUNDIALS ARKODE ERKStep, adaptive explicit Runge–Kutta (default table)
  SimbodyRkm,   // Simbody's RungeKuttaMersonIntegrator (drives a SimTK::System, see plant)
  SimbodyCpodes,// Simbody's CPodesIntegrator (BDF)
  Rk4,          // classic fixed-step 4th-order Runge–Kutta, step h (a reference)
};

// "cvode-bdf" | "cvode-adams" | "arkode-erk" | "simbody-rkm" | "simbody-cpodes" | "rk4".
std::string toString(Method method);
Method methodFromString(const std::string& name);  // throws InputError listing the names
bool isErrorControlled(Method method);              // every method but rk4

// The integrator gave up (step size underflow, too many failures...): exit code 3 material.
class IntegrationFailure : public NumericalError {
 public:
  using NumericalError::NumericalError;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual Method method() const = 0;
  // (Re)starts at (t0, y0), discarding history; the next advance takes a fresh first step.
  virtual void reset(double t0, const std::vector<double>& y0) = 0;
  // Advances to exactly t_end and returns y(t_end). Zero crossings of the system's event
  // functions on the way are located and appended to `crossings` (the integration continues
  // past them). Throws IntegrationFailure with the time and the method's reason; an exception
  // thrown by the system's derivative() or events() propagates unchanged. After either, reset()
  // before advancing again.
  virtual std::vector<double> advanceTo(double t_end, std::vector<EventCrossing>* crossings) = 0;
  virtual Statistics statistics() const = 0;
};

// The integrators over a plain OdeSystem: CvodeBdf, CvodeAdams, ArkodeErk, Rk4 (step
// fixed_step, which must be > 0 for Rk4). The Simbody methods need the plant's Simbody
// system and are made by the plant.
std::unique_ptr<Integrator> makeOdeIntegrator(Method method, OdeSystem& system,
                                              const Tolerances& tolerances, double fixed_step);

}  // namespace ecpd::integrators
