#pragma once
// One interface over every integration method ecpd offers. The closed loop restarts the
// integrator at each control tick and disturbance switch (the zero-order-held torque makes
// the right-hand side discontinuous there) and asks it to advance exactly to the next one.
//
// The public calls are not virtual: they check their arguments, keep the time, the state and
// the restart count, and then call the method's protected steps (doReset, doAdvance,
// doStatistics), so that no method can skip a check (Drake's IntegratorBase is built the same
// way).
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/errors.h"
#include "integrators/ode.h"

namespace ecpd::integrators {

enum class Method {
  CvodeBdf,    // SUNDIALS CVODE, variable-order BDF with Newton iteration, dense linear solver
  CvodeAdams,  // SUNDIALS CVODE, variable-order Adams–Moulton with fixed-point iteration
  ArkodeErk,   // SUNDIALS ARKODE ERKStep, adaptive explicit Runge–Kutta (Dormand–Prince 5(4))
  SimbodyRkm,  // Simbody's RungeKuttaMersonIntegrator (drives a SimTK::System, see plant)
  SimbodyCpodes,  // Simbody's CPodesIntegrator (BDF)
  Rk4,            // classic fixed-step 4th-order Runge–Kutta, step h (a reference)
};

// "cvode-bdf" | "cvode-adams" | "arkode-erk" | "simbody-rkm" | "simbody-cpodes" | "rk4".
std::string toString(Method method);
Method methodFromString(const std::string& name);  // throws InputError listing the names
bool isErrorControlled(Method method);             // every method but rk4

// The integrator gave up (step size underflow, too many failures...): exit code 3 material.
class IntegrationFailure : public NumericalError {
 public:
  using NumericalError::NumericalError;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  Method method() const { return method_; }
  int size() const { return size_; }
  // (Re)starts at (t0, y0), discarding history and step size: the next advance is a cold start.
  void reset(double t0, const std::vector<double>& y0);
  // The right-hand side jumps at t0 (a control tick, a switch) while the state carries on from
  // y0: whatever assumed a smooth f is discarded, but a one-step method keeps its step-size
  // estimate, since the state's scale has not changed. Multistep methods restart as reset().
  void restartAfterJump(double t0, const std::vector<double>& y0);
  // Advances to exactly t_end and returns y(t_end). Zero crossings of the system's event
  // functions on the way are located and appended to `crossings` (the integration continues
  // past them). Throws IntegrationFailure with the time and the method's reason; an exception
  // thrown by the system's derivative() or events() propagates unchanged. After either, reset()
  // before advancing again.
  std::vector<double> advanceTo(double t_end, std::vector<EventCrossing>* crossings) {
    return advanceTo(t_end, crossings, t_end);
  }
  // The same where the right-hand side is known to stay smooth up to smooth_until ≥ t_end (the
  // continuous-time law between switches: its output instants are not events). A method with
  // dense output (CVODE, ARKODE) may then step past t_end and give y(t_end) from its
  // interpolant, accurate to its local error; the others stop at t_end as above. The
  // integration must not go beyond smooth_until without a restart.
  std::vector<double> advanceTo(double t_end, std::vector<EventCrossing>* crossings,
                                double smooth_until);
  // Work since construction, summed over restarts.
  Statistics statistics() const;

 protected:
  Integrator(Method method, int size);
  enum class Start { Cold, AfterJump };
  // y0 has size() values; t0 is finite.
  virtual void doReset(double t0, const std::vector<double>& y0, Start start) = 0;
  // From the current time t to t_end > t (both finite); returns y(t_end) (size() values). The
  // right-hand side is smooth up to smooth_until ≥ t_end (see advanceTo).
  virtual std::vector<double> doAdvance(double t, double t_end, double smooth_until,
                                        std::vector<EventCrossing>* crossings) = 0;
  // Steps, evaluations and failures; restarts are counted here, by the interface.
  virtual Statistics doStatistics() const = 0;

 private:
  void start(double t0, const std::vector<double>& y0, Start start);

  Method method_;
  int size_;
  bool ready_ = false;  // reset since construction or since the last failure
  double t_ = 0.0;
  std::vector<double> y_;
  long restarts_ = 0;
};

// The integrators over a plain OdeSystem: CvodeBdf, CvodeAdams, ArkodeErk, Rk4 (step
// fixed_step, which must be > 0 for Rk4). The Simbody methods need the plant's Simbody
// system and are made by the plant.
std::unique_ptr<Integrator> makeOdeIntegrator(Method method, OdeSystem& system,
                                              const Tolerances& tolerances, double fixed_step);

}  // namespace ecpd::integrators
