#pragma once
// Classic fixed-step 4th-order Runge–Kutta: the reference the adaptive methods are compared
// with (its error behaves as C·h⁴, independent of any tolerance heuristics).
#include <vector>

#include "integrators/integrator.h"

namespace ecpd::integrators {

class Rk4Integrator final : public Integrator {
 public:
  // step > 0 and finite. Keeps a reference to `system`, which must outlive it.
  Rk4Integrator(OdeSystem& system, double step);

 private:
  // A restart, after a jump or not, only sets the state: fixed steps have nothing to keep.
  void doReset(double t0, const std::vector<double>& y0, Start start) override;
  // Steps of h from the last reset; the last step of an interval is shortened to land on
  // t_end (skipped if what remains is below 1e-12·h). Events: a sign change of g_i between two
  // step ends is located by linear interpolation of g_i between them (error O(h²), a
  // reference method needs no better). A non-finite state throws IntegrationFailure.
  std::vector<double> doAdvance(double t, double t_end, double smooth_until,
                                std::vector<EventCrossing>* crossings) override;
  Statistics doStatistics() const override { return stats_; }
  void step(double t, double h);  // y_ ← RK4 step from (t, y_) of size h

  OdeSystem& system_;
  double h_;
  double t_ = 0.0;
  std::vector<double> y_;
  std::vector<double> g_prev_, g_;  // event values at the last step end, scratch
  std::vector<double> k1_, k2_, k3_, k4_, tmp_;
  Statistics stats_;
};

}  // namespace ecpd::integrators
