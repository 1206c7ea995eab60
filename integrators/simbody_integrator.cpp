#include "integrators/simbody_integrator.h"

#include <fmt/format.h>

#include <stdexcept>

#include "common/errors.h"
#include "model/simbody_system.h"

namespace ecpd::integrators {
namespace {

class SimbodyIntegrator : public Integrator {
 public:
  SimbodyIntegrator(Method method, model::RobotWorkspace& plant, model::AppliedForces forces,
                    OdeSystem& events, const Tolerances& tol)
      : Integrator(method, events.size()),
        impl_(plant.simbody()),
        events_(events),
        n_(plant.dof()) {
    if (method == Method::SimbodyRkm)
      integ_ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(impl_.system);
    else
      integ_ = std::make_unique<SimTK::CPodesIntegrator>(impl_.system, SimTK::CPodes::BDF,
                                                         SimTK::CPodes::Newton);
    // Simbody integrates its own (q, u): an ODE with more states (quadratures) cannot ride along.
    if (events.size() != 2 * n_)
      throw std::invalid_argument(
          fmt::format("{}: the system has {} states; Simbody's integrators carry only (q, u), {}",
                      toString(method), events.size(), 2 * n_));
    impl_.applied_forces = std::move(forces);
    integ_->setAccuracy(tol.rtol);
    integ_->setReturnEveryInternalStep(true);  // to watch the event functions step by step
  }

  ~SimbodyIntegrator() override { impl_.applied_forces = nullptr; }

 private:
  // Simbody's integrators have no notion of a jump: every restart initialises them afresh.
  void doReset(double t0, const std::vector<double>& y0, Start) override {
    accumulate();
    SimTK::State s = impl_.state;
    s.setTime(t0);
    SimTK::Vector& q = s.updQ();
    SimTK::Vector& u = s.updU();
    for (int i = 0; i < n_; ++i) {
      q[i] = y0[i];
      u[i] = y0[n_ + i];
    }
    integ_->initialize(s);
    integ_->resetAllStatistics();
    initialized_ = true;
    t_ = t0;
    y_ = y0;
    g_.assign(events_.eventCount(), 0.0);
    if (!g_.empty()) events_.events(t_, y_.data(), g_.data());
  }

  // Simbody's integrators stop at t_end whatever the smoothness beyond it.
  std::vector<double> doAdvance(double, double t_end, double,
                                std::vector<EventCrossing>* crossings) override {
    std::vector<double> g_new(g_.size());
    while (t_ < t_end) {
      SimTK::Integrator::SuccessfulStepStatus status;
      try {
        status = integ_->stepTo(t_end, t_end);
      } catch (const std::exception& e) {
        throw IntegrationFailure(
            fmt::format("{}: integration failed at t = {}: {}", toString(method()), t_, e.what()));
      }
      if (status == SimTK::Integrator::EndOfSimulation)
        throw IntegrationFailure(fmt::format(
            "{}: integration ended at t = {}: {}", toString(method()), t_,
            SimTK::Integrator::getTerminationReasonString(integ_->getTerminationReason())));
      const SimTK::State& s = integ_->getState();
      std::vector<double> y(2 * n_);
      for (int i = 0; i < n_; ++i) {
        y[i] = s.getQ()[i];
        y[n_ + i] = s.getU()[i];
      }
      const double t = s.getTime();
      if (!g_.empty()) {
        events_.events(t, y.data(), g_new.data());
        for (std::size_t k = 0; k < g_.size(); ++k)
          if ((g_[k] < 0.0) != (g_new[k] < 0.0) && crossings) {
            const double w = g_[k] / (g_[k] - g_new[k]);  // linear interpolation of g
            crossings->push_back(
                {t_ + w * (t - t_), static_cast<int>(k), g_new[k] > g_[k] ? 1 : -1});
          }
        g_ = g_new;
      }
      t_ = t;
      y_ = y;
    }
    return y_;
  }

  Statistics doStatistics() const override {
    Statistics s = total_;
    if (!initialized_) return s;  // Simbody asserts on statistics before initialize()
    s.steps += integ_->getNumStepsTaken();
    s.rhs_evaluations += integ_->getNumRealizations();
    s.error_test_failures += integ_->getNumErrorTestFailures();
    s.solver_failures += integ_->getNumConvergenceTestFailures();
    return s;
  }

  void accumulate() { total_ = doStatistics(); }

  model::RobotWorkspace::Simbody& impl_;
  OdeSystem& events_;
  int n_;
  std::unique_ptr<SimTK::Integrator> integ_;
  double t_ = 0.0;
  std::vector<double> y_, g_;
  Statistics total_;
  bool initialized_ = false;
};

}  // namespace

std::unique_ptr<Integrator> makeSimbodyIntegrator(Method method, model::RobotWorkspace& plant,
                                                  model::AppliedForces forces, OdeSystem& events,
                                                  const Tolerances& tolerances) {
  // Simbody's MultibodySystem has no armature: its integrators would drop it silently.
  if (plant.model().hasArmature())
    throw InputError(
        fmt::format("integrator.method: {} integrates Simbody's own system, which carries no "
                    "armature; with model.armature or model.srdf use cvode-bdf, cvode-adams, "
                    "arkode-erk or rk4",
                    toString(method)));
  return std::make_unique<SimbodyIntegrator>(method, plant, std::move(forces), events, tolerances);
}

}  // namespace ecpd::integrators
