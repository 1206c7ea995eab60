#pragma once
// Simbody's own integrators (RungeKuttaMerson, CPodes) behind the Integrator interface. They
// integrate the model's Simbody system itself, realized to Acceleration, with the plant's
// forces supplied through RobotModel::Impl::applied_forces; the OdeSystem is used only for
// its event functions, located between internal steps by linear interpolation.
#include <memory>

#include "integrators/integrator.h"
#include "model/robot_model.h"

namespace ecpd::integrators {

// method is SimbodyRkm or SimbodyCpodes. The plant's applied_forces must be set by the
// caller for as long as the integrator is used. Tolerances: Simbody has one relative
// accuracy; rtol is used for it (atol has no Simbody counterpart).
std::unique_ptr<Integrator> makeSimbodyIntegrator(Method method, const model::RobotModel& plant,
                                                  OdeSystem& events, const Tolerances& tolerances);

}  // namespace ecpd::integrators
