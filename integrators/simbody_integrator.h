#pragma once
// Simbody's own integrators (RungeKuttaMerson, CPodes) behind the Integrator interface. They
// integrate the plant workspace's Simbody system itself, realized to Acceleration, with the
// plant's forces given explicitly; the OdeSystem is used only for its event functions, located
// between internal steps by linear interpolation.
#include <memory>

#include "integrators/integrator.h"
#include "model/robot_model.h"

namespace ecpd::integrators {

// method is SimbodyRkm or SimbodyCpodes. `forces` are the plant's forces beyond gravity; the
// integrator installs them in the workspace's Simbody system and removes them when destroyed,
// so the workspace must outlive it and serve no other integrator meanwhile. Tolerances:
// Simbody has one relative accuracy; rtol is used for it (atol has no Simbody counterpart).
std::unique_ptr<Integrator> makeSimbodyIntegrator(Method method, model::RobotWorkspace& plant,
                                                  model::AppliedForces forces, OdeSystem& events,
                                                  const Tolerances& tolerances);

}  // namespace ecpd::integrators
