#include "integrators/rk4_integrator.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ecpd::integrators {

Rk4Integrator::Rk4Integrator(OdeSystem& system, double step)
    : Integrator(Method::Rk4, system.size()), system_(system), h_(step) {
  if (!(step > 0.0) || !std::isfinite(step)) {
    throw std::invalid_argument("rk4: the fixed step must be positive and finite, got " +
                                std::to_string(step));
  }
  const auto n = static_cast<std::size_t>(size());
  y_.assign(n, 0.0);
  k1_.assign(n, 0.0);
  k2_.assign(n, 0.0);
  k3_.assign(n, 0.0);
  k4_.assign(n, 0.0);
  tmp_.assign(n, 0.0);
  const auto m = static_cast<std::size_t>(std::max(0, system.eventCount()));
  g_prev_.assign(m, 0.0);
  g_.assign(m, 0.0);
}

void Rk4Integrator::doReset(double t0, const std::vector<double>& y0, Start) {
  t_ = t0;
  y_ = y0;
  if (!g_prev_.empty()) system_.events(t_, y_.data(), g_prev_.data());
}

void Rk4Integrator::step(double t, double h) {
  const std::size_t n = y_.size();
  system_.derivative(t, y_.data(), k1_.data());
  for (std::size_t i = 0; i < n; ++i) tmp_[i] = y_[i] + 0.5 * h * k1_[i];
  system_.derivative(t + 0.5 * h, tmp_.data(), k2_.data());
  for (std::size_t i = 0; i < n; ++i) tmp_[i] = y_[i] + 0.5 * h * k2_[i];
  system_.derivative(t + 0.5 * h, tmp_.data(), k3_.data());
  for (std::size_t i = 0; i < n; ++i) tmp_[i] = y_[i] + h * k3_[i];
  system_.derivative(t + h, tmp_.data(), k4_.data());
  for (std::size_t i = 0; i < n; ++i) {
    y_[i] += h / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
  }
  ++stats_.steps;
  stats_.rhs_evaluations += 4;
}

std::vector<double> Rk4Integrator::doAdvance(double, double t_end, double,
                                             std::vector<EventCrossing>* crossings) {
  // Step ends are t_start + k·h rather than a running sum, so that round-off does not
  // accumulate over the interval; the last step ends on t_end exactly.
  const double t_start = t_;
  for (long k = 1;; ++k) {
    const double t_next = t_start + static_cast<double>(k) * h_;
    const double remaining = t_end - t_;
    if (remaining <= 1e-12 * h_) break;
    const bool last = t_next >= t_end - 1e-12 * h_;
    const double t_to = last ? t_end : t_next;
    step(t_, t_to - t_);
    for (double v : y_) {
      if (!std::isfinite(v)) {
        std::ostringstream out;
        out.precision(std::numeric_limits<double>::max_digits10);
        out << "rk4: integration failed at t = " << t_ << ": the state became non-finite in "
            << "the step to t = " << t_to;
        throw IntegrationFailure(out.str());
      }
    }
    if (!g_.empty()) {
      system_.events(t_to, y_.data(), g_.data());
      for (std::size_t i = 0; i < g_.size(); ++i) {
        const double g0 = g_prev_[i], g1 = g_[i];
        // A crossing: strict sign change, or reaching 0 from non-zero. Leaving 0 is not
        // one (that zero was reported when it was reached, or is the start point).
        const bool crossed = (g0 < 0.0 && g1 >= 0.0) || (g0 > 0.0 && g1 <= 0.0);
        if (crossed && crossings) {
          // Linear interpolation of g between the step ends.
          const double tc = t_ + (t_to - t_) * (g0 / (g0 - g1));
          crossings->push_back({tc, static_cast<int>(i), g1 > g0 ? +1 : -1});
        }
      }
      g_prev_.swap(g_);
    }
    t_ = t_to;
    if (last) break;
  }
  t_ = t_end;
  return y_;
}

}  // namespace ecpd::integrators
