#pragma once
// The SUNDIALS methods behind Integrator. SUNDIALS types stay in the .cpp files (which are
// pre-linked with SUNDIALS 6.4, integrators/CMakeLists.txt), so this header needs none.
#include <memory>

#include "integrators/integrator.h"

namespace ecpd::integrators {

// CVODE: BDF with Newton iteration and a direct linear solver (the system's Jacobian where it
// has one, OdeSystem::hasJacobian; else difference quotients): dense LU, or the n×n block
// solve where the system declares a second-order Jacobian (OdeSystem::secondOrderJacobian,
// integrators/second_order_newton.h), or
// Adams–Moulton with fixed-point iteration (no matrix). Both multistep: every restart, after a
// jump included, is a CVodeReInit (history and step size discarded).
// method: CvodeBdf or CvodeAdams. Keeps a reference to `system`, which must outlive it.
std::unique_ptr<Integrator> makeCvodeIntegrator(Method method, OdeSystem& system,
                                                const Tolerances& tolerances);

// ARKODE ERKStep with the Dormand–Prince 5(4) table: adaptive explicit Runge–Kutta for
// non-stiff systems, no Jacobian. One-step: a restart after a jump (ERKStepReset) keeps the
// step-size controller's history; reset() is an ERKStepReInit.
std::unique_ptr<Integrator> makeArkodeIntegrator(OdeSystem& system, const Tolerances& tolerances);

}  // namespace ecpd::integrators
