// The integrators over a plain OdeSystem (integrators/integrator.h): accuracy against closed
// forms, restarts as the closed loop does them, RK4's order, root finding, landing exactly on
// t_end, failures, names. Each property check has a twin built to break it, showing that the
// check discriminates. The binary also links Simbody (through ecpd_model) and runs its CPodes
// integrator beside CVODE: the clash of Simbody's bundled old SUNDIALS with SUNDIALS 6.4
// (ARCHITECTURE.md, pitfall 2) would break one of them here.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/errors.h"
#include "integrators/integrator.h"
#include "integrators/second_order_newton.h"
#include "integrators/simbody_integrator.h"
#include "model/simbody_guard.h"
#include "model/urdf_chain.h"

namespace ecpd::integrators {
namespace {

const double kPi = std::acos(-1.0);
const std::vector<Method> kAdaptive = {Method::CvodeBdf, Method::CvodeAdams, Method::ArkodeErk};
const std::vector<Method> kAll = {Method::CvodeBdf, Method::CvodeAdams, Method::ArkodeErk,
                                  Method::Rk4};

std::string nameOf(const testing::TestParamInfo<Method>& info) {
  std::string s = toString(info.param);
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
}

// x'' = −ω² x − 2ζω x', y = (x, x'); optionally g₀ = x and g₁ = x + 2 (never 0 for |x| < 2).
// Records how often and how far in time derivative() was called.
class Oscillator : public OdeSystem {
 public:
  Oscillator(double omega, double zeta, int events = 0)
      : omega_(omega), zeta_(zeta), events_(events) {}
  int size() const override { return 2; }
  void derivative(double t, const double* y, double* ydot) override {
    ++calls;
    max_t = std::max(max_t, t);
    ydot[0] = y[1];
    ydot[1] = -omega_ * omega_ * y[0] - 2.0 * zeta_ * omega_ * y[1];
  }
  int eventCount() const override { return events_; }
  void events(double, const double* y, double* g) override {
    if (events_ > 0) g[0] = y[0];
    if (events_ > 1) g[1] = y[0] + 2.0;
  }
  // The closed form for ζ < 1 from (x0, v0) at t = 0.
  std::vector<double> exact(double t, double x0, double v0) const {
    const double wd = omega_ * std::sqrt(1.0 - zeta_ * zeta_);
    const double a = x0, b = (v0 + zeta_ * omega_ * x0) / wd;
    const double e = std::exp(-zeta_ * omega_ * t), c = std::cos(wd * t), s = std::sin(wd * t);
    const double x = e * (a * c + b * s);
    const double v = -zeta_ * omega_ * x + e * (-a * wd * s + b * wd * c);
    return {x, v};
  }
  long calls = 0;
  double max_t = -std::numeric_limits<double>::infinity();

 private:
  double omega_, zeta_;
  int events_;
};

const double kOmega = 2.0 * kPi;  // 1 Hz
const double kZeta = 0.1;
const std::vector<double> kY0 = {1.0, 0.0};

std::unique_ptr<Integrator> make(Method m, OdeSystem& system, double rtol, double atol,
                                 double h = 1e-3) {
  Tolerances tol;
  tol.rtol = rtol;
  tol.atol = atol;
  return makeOdeIntegrator(m, system, tol, h);
}

double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// Max error against the closed form at t = 0.25, 0.5, ..., 5.
double maxErrorToFive(Method m, double rtol, double atol, double h = 1e-3) {
  Oscillator osc(kOmega, kZeta);
  auto integ = make(m, osc, rtol, atol, h);
  integ->reset(0.0, kY0);
  double err = 0.0;
  for (int k = 1; k <= 20; ++k) {
    const double t = 0.25 * k;
    err = std::max(err, maxAbsDiff(integ->advanceTo(t, nullptr), osc.exact(t, 1.0, 0.0)));
  }
  return err;
}

// ---------------------------------------------------------------------------------------
// 1. Accuracy

class Adaptive : public testing::TestWithParam<Method> {};
INSTANTIATE_TEST_SUITE_P(Methods, Adaptive, testing::ValuesIn(kAdaptive), nameOf);

class AnyMethod : public testing::TestWithParam<Method> {};
INSTANTIATE_TEST_SUITE_P(Methods, AnyMethod, testing::ValuesIn(kAll), nameOf);

TEST_P(Adaptive, DampedOscillatorAtTightToleranceMatchesTheClosedForm) {
  EXPECT_LE(maxErrorToFive(GetParam(), 1e-10, 1e-12), 1e-7);
}

TEST_P(Adaptive, LooseToleranceFailsTheTightErrorBound) {
  // The twin: at rtol 1e-3 the same comparison is far above 1e-7.
  EXPECT_GT(maxErrorToFive(GetParam(), 1e-3, 1e-6), 1e-5);
}

TEST(Accuracy, MethodsAgreeWithEachOtherAndWithRk4) {
  std::vector<std::vector<double>> finals;
  for (Method m : kAll) {
    Oscillator osc(kOmega, kZeta);
    auto integ = make(m, osc, 1e-10, 1e-12, 1e-3);
    integ->reset(0.0, kY0);
    finals.push_back(integ->advanceTo(5.0, nullptr));
  }
  for (std::size_t i = 1; i < finals.size(); ++i) {
    EXPECT_LE(maxAbsDiff(finals[0], finals[i]), 2e-7) << toString(kAll[i]);
  }
  EXPECT_LE(maxErrorToFive(Method::Rk4, 0, 0, 1e-3), 1e-7);
}

// ---------------------------------------------------------------------------------------
// 2. Restarts, as the closed loop does them: reset at every 1 ms tick with the state fed back.

enum class Restart { Cold, AfterJump };

std::vector<double> advanceWithRestarts(Integrator& integ, double t_end, double dt,
                                        bool through_float = false, Restart how = Restart::Cold) {
  std::vector<double> y = kY0;
  integ.reset(0.0, y);
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int k = 1; k <= n; ++k) {
    y = integ.advanceTo(k * dt, nullptr);
    if (through_float) {
      for (double& v : y) v = static_cast<float>(v);
    }
    if (how == Restart::Cold)
      integ.reset(k * dt, y);
    else
      integ.restartAfterJump(k * dt, y);
  }
  return y;
}

// Tolerances are per step, and every restart sends CVODE back to order 1 with small steps:
// measured to t = 0.5 at rtol 1e-10, one advance errs by 2e-9 (BDF) / 1e-10 (Adams), 500
// restarts by 2.5e-7 / 1.6e-8 (ERK: 3e-11 / 8e-12). At rtol 1e-12 the restarted errors are
// 8e-10 / 1e-10 / 3e-13, hence the tolerances and the bound here.
constexpr double kRestartRtol = 1e-12, kRestartAtol = 1e-14, kRestartBound = 5e-9;

// One advance to t = 0.5 beside an advance restarted every 1 ms (advanceWithRestarts), each on
// its own oscillator, at the restart tolerances.
struct RestartComparison {
  std::vector<double> y_one, y_many, exact;
  Statistics one, many;
};

RestartComparison compareRestarts(Method m, bool through_float = false,
                                  Restart how = Restart::Cold) {
  Oscillator a(kOmega, kZeta), b(kOmega, kZeta);
  auto one = make(m, a, kRestartRtol, kRestartAtol);
  auto many = make(m, b, kRestartRtol, kRestartAtol);
  one->reset(0.0, kY0);
  RestartComparison c;
  c.y_one = one->advanceTo(0.5, nullptr);
  c.y_many = advanceWithRestarts(*many, 0.5, 1e-3, through_float, how);
  c.exact = a.exact(0.5, 1.0, 0.0);
  c.one = one->statistics();
  c.many = many->statistics();
  return c;
}

TEST_P(AnyMethod, RestartsEvery1msGiveTheSameSolutionAsOneAdvance) {
  const RestartComparison c = compareRestarts(GetParam());
  EXPECT_LE(maxAbsDiff(c.y_one, c.y_many), kRestartBound);
  EXPECT_LE(maxAbsDiff(c.y_many, c.exact), kRestartBound);
  EXPECT_EQ(c.one.restarts, 1);
  EXPECT_EQ(c.many.restarts, 501);  // the first reset and one per tick
  EXPECT_GE(c.many.steps, 500);
}

TEST_P(AnyMethod, StateFedBackThroughFloatBreaksTheRestartComparison) {
  // The twin: the same comparison catches a feedback that loses the state (float: ~6e-8
  // relative per tick).
  const RestartComparison c = compareRestarts(GetParam(), true);
  EXPECT_GT(maxAbsDiff(c.y_one, c.y_many), 10 * kRestartBound);
}

// A restart after a jump (the closed loop's tick) is as exact as a cold one for every method.
TEST_P(AnyMethod, RestartsAfterAJumpEvery1msGiveTheSameSolutionAsOneAdvance) {
  const RestartComparison c = compareRestarts(GetParam(), false, Restart::AfterJump);
  EXPECT_LE(maxAbsDiff(c.y_one, c.y_many), kRestartBound);
  EXPECT_EQ(c.many.restarts, 501);
}

// What restartAfterJump buys: ARKODE's ERK keeps its step size, so 1 ms ticks cost about one
// step each instead of a fresh start's several; the multistep CVODE methods restart cold either
// way, the same number of steps (the twin: the comparison sees a method that keeps nothing).
TEST(RestartAfterJump, KeepsTheOneStepMethodsStepSizeAndNotTheMultistepMethods) {
  const auto steps = [](Method m, Restart how) {
    Oscillator osc(kOmega, kZeta);
    auto integ = make(m, osc, 1e-8, 1e-10);
    advanceWithRestarts(*integ, 0.5, 1e-3, false, how);
    return static_cast<double>(integ->statistics().steps);
  };
  EXPECT_LT(steps(Method::ArkodeErk, Restart::AfterJump),
            0.6 * steps(Method::ArkodeErk, Restart::Cold));
  EXPECT_EQ(steps(Method::CvodeBdf, Restart::AfterJump), steps(Method::CvodeBdf, Restart::Cold));
  EXPECT_EQ(steps(Method::CvodeAdams, Restart::AfterJump),
            steps(Method::CvodeAdams, Restart::Cold));
}

// The interface checks its arguments for every method: no implementation can skip them.
TEST_P(AnyMethod, TheInterfaceRefusesMisuse) {
  Oscillator osc(kOmega, kZeta);
  auto integ = make(GetParam(), osc, 1e-8, 1e-10);
  EXPECT_THROW(integ->advanceTo(1.0, nullptr), std::logic_error);        // before reset
  EXPECT_THROW(integ->reset(0.0, {1.0}), std::invalid_argument);         // wrong size
  EXPECT_THROW(integ->reset(std::nan(""), kY0), std::invalid_argument);  // no time
  integ->reset(1.0, kY0);
  EXPECT_THROW(integ->advanceTo(0.5, nullptr), std::invalid_argument);  // backwards
  EXPECT_THROW(integ->advanceTo(std::nan(""), nullptr), std::invalid_argument);
  EXPECT_THROW(integ->advanceTo(1.5, nullptr, 1.4), std::invalid_argument);  // smooth too briefly
  EXPECT_EQ(integ->advanceTo(1.0, nullptr), kY0);                            // no time passes
  EXPECT_NO_THROW(integ->advanceTo(1.001, nullptr));
  EXPECT_EQ(integ->statistics().restarts, 1);
}

// Simbody's integrators drive the plant's own system, and go through the same checks.
TEST(SimbodyMethods, TheInterfaceRefusesMisuse) {
  const ecpd::model::RobotModel plant_model(ecpd::model::loadUrdfChain(
      std::string(ECPD_SOURCE_DIR) + "/model/talos/talos_right_arm.urdf", {}));
  ecpd::model::RobotWorkspace plant(plant_model);
  struct Still : OdeSystem {
    int size() const override { return 14; }
    void derivative(double, const double*, double* ydot) override {
      std::fill(ydot, ydot + 14, 0.0);
    }
  } events;
  for (Method m : {Method::SimbodyRkm, Method::SimbodyCpodes}) {
    SCOPED_TRACE(toString(m));
    auto integ = ecpd::integrators::makeSimbodyIntegrator(m, plant, nullptr, events, {});
    EXPECT_THROW(integ->advanceTo(1.0, nullptr), std::logic_error);
    EXPECT_THROW(integ->reset(0.0, {1.0, 2.0}), std::invalid_argument);
    integ->reset(0.0, std::vector<double>(14, 0.0));
    EXPECT_THROW(integ->advanceTo(-1.0, nullptr), std::invalid_argument);
    EXPECT_EQ(integ->advanceTo(1e-3, nullptr).size(), 14u);
  }
}

TEST_P(AnyMethod, StatisticsAccumulateOverRestartsAndCountEveryRhsCall) {
  Oscillator osc(kOmega, kZeta);
  auto integ = make(GetParam(), osc, 1e-10, 1e-12);
  integ->reset(0.0, kY0);
  integ->advanceTo(1e-3, nullptr);
  const Statistics first = integ->statistics();
  ASSERT_GT(first.steps, 0);
  // The same interval again from the same state: the work doubles exactly if the solver's
  // counters restart at zero and are summed (triples if they were not zeroed).
  integ->reset(0.0, kY0);
  integ->advanceTo(1e-3, nullptr);
  const Statistics second = integ->statistics();
  EXPECT_EQ(second.steps, 2 * first.steps);
  EXPECT_EQ(second.rhs_evaluations, 2 * first.rhs_evaluations);
  EXPECT_EQ(second.restarts, 2);
  EXPECT_EQ(second.rhs_evaluations, osc.calls);
  if (GetParam() == Method::Rk4) {
    EXPECT_EQ(second.rhs_evaluations, 4 * second.steps);
  }
}

// ---------------------------------------------------------------------------------------
// 3. RK4's order of convergence

using Stepper = std::function<std::vector<double>(double h)>;  // y(T) with step h

// Observed orders log2(e(h)/e(h/2)) and log2(e(h/2)/e(h/4)).
std::vector<double> observedOrders(const Stepper& run, double h, const std::vector<double>& ref) {
  const double e1 = maxAbsDiff(run(h), ref), e2 = maxAbsDiff(run(h / 2), ref),
               e3 = maxAbsDiff(run(h / 4), ref);
  return {std::log2(e1 / e2), std::log2(e2 / e3)};
}

const double kOrderT = 2.0;

std::vector<double> rk4To(double h) {
  Oscillator osc(kOmega, kZeta);
  auto integ = make(Method::Rk4, osc, 0, 0, h);
  integ->reset(0.0, kY0);
  return integ->advanceTo(kOrderT, nullptr);
}

std::vector<double> eulerTo(double h) {  // explicit Euler, first order
  Oscillator osc(kOmega, kZeta);
  std::vector<double> y = kY0, f(2);
  const int n = static_cast<int>(std::lround(kOrderT / h));
  for (int k = 0; k < n; ++k) {
    osc.derivative(k * h, y.data(), f.data());
    for (int i = 0; i < 2; ++i) y[i] += h * f[i];
  }
  return y;
}

TEST(Rk4, ObservedOrderIsFour) {
  const Oscillator osc(kOmega, kZeta);
  for (double p : observedOrders(rk4To, 0.01, osc.exact(kOrderT, 1.0, 0.0))) {
    EXPECT_GE(p, 3.8);
    EXPECT_LE(p, 4.2);
  }
}

TEST(Rk4, TheOrderEstimatorGivesOneForExplicitEuler) {
  // The twin: a first-order method fails the [3.8, 4.2] check and the estimator says ~1.
  const Oscillator osc(kOmega, kZeta);
  for (double p : observedOrders(eulerTo, 1e-4, osc.exact(kOrderT, 1.0, 0.0))) {
    EXPECT_GE(p, 0.9);
    EXPECT_LE(p, 1.1);
    EXPECT_FALSE(p >= 3.8 && p <= 4.2);
  }
}

// ---------------------------------------------------------------------------------------
// 4. Root finding: undamped, x = cos ωt crosses 0 at π/(2ω) + kπ/ω, falling for even k.

// With restarts, the tighter tolerances of the restart tests (see above).
std::vector<EventCrossing> crossingsTo(Method m, double t_end, int events, double restart_dt) {
  Oscillator osc(kOmega, 0.0, events);
  auto integ = restart_dt > 0 ? make(m, osc, kRestartRtol, kRestartAtol, 1e-4)
                              : make(m, osc, 1e-10, 1e-12, 1e-4);
  std::vector<EventCrossing> crossings;
  if (restart_dt <= 0) {
    integ->reset(0.0, kY0);
    integ->advanceTo(t_end, &crossings);
  } else {
    std::vector<double> y = kY0;
    integ->reset(0.0, y);
    const int n = static_cast<int>(std::lround(t_end / restart_dt));
    for (int k = 1; k <= n; ++k) {
      y = integ->advanceTo(k * restart_dt, &crossings);
      integ->reset(k * restart_dt, y);
    }
  }
  return crossings;
}

void expectCosineZeros(Method m, const std::vector<EventCrossing>& crossings) {
  const double tol = m == Method::Rk4 ? 1e-6 : 1e-8;
  ASSERT_EQ(crossings.size(), 4u) << toString(m);  // zeros at 0.25, 0.75, 1.25, 1.75
  for (std::size_t k = 0; k < crossings.size(); ++k) {
    EXPECT_NEAR(crossings[k].t, kPi / (2 * kOmega) + k * kPi / kOmega, tol) << k;
    EXPECT_EQ(crossings[k].index, 0);  // g₁ = x + 2 never crosses
    EXPECT_EQ(crossings[k].direction, k % 2 == 0 ? -1 : +1) << k;
  }
}

TEST_P(AnyMethod, LocatesTheZerosOfCosineWithDirections) {
  expectCosineZeros(GetParam(), crossingsTo(GetParam(), 2.0, 2, 0.0));
}

TEST_P(AnyMethod, LocatesTheZerosAcrossRestartsEvery1ms) {
  expectCosineZeros(GetParam(), crossingsTo(GetParam(), 2.0, 2, 1e-3));
}

TEST_P(AnyMethod, AnEventThatNeverCrossesGivesNoCrossing) {
  // The twin of the above: only g₁ = x + 2, which stays in [1, 3].
  class Shifted : public Oscillator {
   public:
    Shifted() : Oscillator(kOmega, 0.0, 1) {}
    void events(double, const double* y, double* g) override { g[0] = y[0] + 2.0; }
  } osc;
  auto integ = make(GetParam(), osc, 1e-10, 1e-12, 1e-4);
  std::vector<EventCrossing> crossings;
  integ->reset(0.0, kY0);
  integ->advanceTo(2.0, &crossings);
  EXPECT_TRUE(crossings.empty());
}

// ---------------------------------------------------------------------------------------
// 5. Landing exactly on t_end. The right-hand side jumps (×1000) just after t_end, as the
// closed loop's zero-order-held torque does at a tick; a clock state τ' = 1 shows where the
// integration ended.

class JumpAfter : public OdeSystem {
 public:
  explicit JumpAfter(double t_jump) : t_jump_(t_jump) {}
  int size() const override { return 2; }
  void derivative(double t, const double*, double* ydot) override {
    max_t = std::max(max_t, t);
    ydot[0] = t <= t_jump_ ? 1.0 : 1000.0;
    ydot[1] = 1.0;
  }
  double max_t = -std::numeric_limits<double>::infinity();

 private:
  double t_jump_;
};

TEST_P(AnyMethod, AdvanceToLandsExactlyOnTEndAndNeverEvaluatesBeyond) {
  const double t0 = 0.1, t_end = 0.4337;  // not a multiple of rk4's step
  JumpAfter system(t_end);
  auto integ = make(GetParam(), system, 1e-10, 1e-12, 1e-2);
  integ->reset(t0, {0.0, t0});
  const std::vector<double> y = integ->advanceTo(t_end, nullptr);
  EXPECT_LE(system.max_t, t_end + 1e-12);
  EXPECT_NEAR(y[1], t_end, 1e-13);       // the clock says the integration ended at t_end
  EXPECT_NEAR(y[0], t_end - t0, 1e-10);  // nothing of the jump leaked in
}

TEST(AdvanceTo, TheBeyondCheckCatchesAnIntegratorThatStepsPastAndInterpolates) {
  // The twin: fixed Heun steps past t_end and linear interpolation back (what CV_NORMAL does
  // without a stop time) fail both checks above.
  const double t0 = 0.1, t_end = 0.4337, h = 1e-2;
  JumpAfter system(t_end);
  std::vector<double> y = {0.0, t0}, f0(2), f1(2), y_pred(2);
  double t = t0;
  std::vector<double> y_before;
  while (t < t_end) {
    y_before = y;
    system.derivative(t, y.data(), f0.data());
    for (int i = 0; i < 2; ++i) y_pred[i] = y[i] + h * f0[i];
    system.derivative(t + h, y_pred.data(), f1.data());
    for (int i = 0; i < 2; ++i) y[i] += 0.5 * h * (f0[i] + f1[i]);  // exact for the clock
    t += h;
  }
  const double w = (t_end - (t - h)) / h;
  std::vector<double> y_end = {y_before[0] + w * (y[0] - y_before[0]),
                               y_before[1] + w * (y[1] - y_before[1])};
  EXPECT_GT(system.max_t, t_end + 1e-12);
  EXPECT_NEAR(y_end[1], t_end, 1e-13);                  // the clock alone does not show it
  EXPECT_GT(std::abs(y_end[0] - (t_end - t0)), 1e-10);  // the jump does
}

// Output instants inside a stretch where the right-hand side is smooth (the continuous-time
// law's rows between switches): advanceTo(t_out, …, smooth_until) lets CVODE and ARKODE step
// across them and interpolate, but never past smooth_until.
TEST_P(AnyMethod, OutputsInsideASmoothStretchNeverEvaluateBeyondItsEnd) {
  const double t0 = 0.1, t_jump = 0.4337;
  JumpAfter system(t_jump);
  auto integ = make(GetParam(), system, 1e-10, 1e-12, 1e-2);
  integ->reset(t0, {0.0, t0});
  for (double t_out = 0.15; t_out < t_jump; t_out += 0.05) {
    const std::vector<double> y = integ->advanceTo(t_out, nullptr, t_jump);
    EXPECT_NEAR(y[1], t_out, 1e-9);  // the clock: y(t_out), interpolated or not
    EXPECT_NEAR(y[0], t_out - t0, 1e-9);
  }
  const std::vector<double> y = integ->advanceTo(t_jump, nullptr, t_jump);
  EXPECT_LE(system.max_t, t_jump + 1e-12);  // the twin: TheBeyondCheckCatches… above
  EXPECT_NEAR(y[0], t_jump - t0, 1e-10);
}

// The outputs every millisecond of a smooth run: stopping at each (a smooth_until of the output
// itself) against interpolating them. The same accuracy against the closed form; the methods
// with dense output take far fewer steps when they may interpolate, rk4 the same steps.
TEST_P(AnyMethod, InterpolatedOutputsCostFewerStepsAtTheSameAccuracy) {
  const auto run = [&](bool interpolate, double& error) {
    Oscillator osc(kOmega, kZeta);
    auto integ = make(GetParam(), osc, 1e-10, 1e-12, 1e-3);
    integ->reset(0.0, kY0);
    error = 0.0;
    for (int k = 1; k <= 2000; ++k) {
      const double t = 1e-3 * k;
      const std::vector<double> y = integ->advanceTo(t, nullptr, interpolate ? 2.0 : t);
      error = std::max(error, maxAbsDiff(y, osc.exact(t, 1.0, 0.0)));
    }
    return integ->statistics().steps;
  };
  double stop_error = 0.0, interpolated_error = 0.0;
  const long stopping = run(false, stop_error), interpolating = run(true, interpolated_error);
  EXPECT_LE(stop_error, 1e-7);
  EXPECT_LE(interpolated_error, 1e-7);
  if (GetParam() == Method::Rk4)
    EXPECT_EQ(interpolating, stopping);  // fixed steps, landing on each output
  else
    EXPECT_LT(2 * interpolating, stopping);
}

TEST_P(AnyMethod, AnIntervalBelowTheTimeResolutionIsAcceptedAndIntegrationContinues) {
  // Two event times within round-off of each other give such an interval; CVODE and ARKODE
  // refuse it as a first step (..._TOO_CLOSE).
  Oscillator osc(kOmega, kZeta);
  auto integ = make(GetParam(), osc, 1e-10, 1e-12, 1e-3);
  const double t1 = 1.0;
  const std::vector<double> y1 = osc.exact(t1, 1.0, 0.0);
  integ->reset(t1, y1);
  const double t2 = std::nextafter(t1, 2.0);
  std::vector<double> y = integ->advanceTo(t2, nullptr);
  EXPECT_LE(maxAbsDiff(y, y1), 1e-14);
  integ->reset(t2, y);
  y = integ->advanceTo(1.5, nullptr);
  EXPECT_LE(maxAbsDiff(y, osc.exact(1.5, 1.0, 0.0)), 1e-8);
}

// ---------------------------------------------------------------------------------------
// 6. Failures. An exception thrown by the system's derivative() is rethrown unchanged by
// advanceTo (it does not unwind through SUNDIALS's C code: the callback keeps it and stops the
// solver). A solver failure is an IntegrationFailure naming the method and the time. SUNDIALS
// prints nothing.

class ThrowsAfter : public Oscillator {
 public:
  explicit ThrowsAfter(double t_throw) : Oscillator(kOmega, kZeta), t_throw_(t_throw) {}
  void derivative(double t, const double* y, double* ydot) override {
    if (armed && t > t_throw_) {
      ++throws;
      throw std::runtime_error("plant failed at t > 0.5");
    }
    Oscillator::derivative(t, y, ydot);
  }
  bool armed = true;
  int throws = 0;

 private:
  double t_throw_;
};

TEST_P(AnyMethod, AnExceptionFromDerivativeIsRethrownAndTheIntegratorRecovers) {
  ThrowsAfter system(0.5);
  auto integ = make(GetParam(), system, 1e-10, 1e-12);
  integ->reset(0.0, kY0);
  testing::internal::CaptureStderr();
  try {
    integ->advanceTo(1.0, nullptr);
    ADD_FAILURE() << "no exception";
  } catch (const IntegrationFailure& e) {
    ADD_FAILURE() << "IntegrationFailure instead of the system's exception: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "plant failed at t > 0.5");
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  // The first throw ends the advance: the solver does not retry with smaller steps (CVODE's
  // fixed-point iteration would, 83000 times here, without the callbacks' guard).
  EXPECT_EQ(system.throws, 1);
  // Nothing is left broken: a reset integrates normally.
  system.armed = false;
  integ->reset(0.0, kY0);
  EXPECT_LE(maxAbsDiff(integ->advanceTo(1.0, nullptr), system.exact(1.0, 1.0, 0.0)), 1e-8);
}

class BlowUp : public OdeSystem {  // y' = y², y(0) = 1: y = 1/(1 − t), infinite at t = 1
 public:
  int size() const override { return 1; }
  void derivative(double, const double* y, double* ydot) override { ydot[0] = y[0] * y[0]; }
};

// The number after "t = " in a message, NaN if none.
double timeIn(const std::string& message) {
  const auto at = message.find("t = ");
  if (at == std::string::npos) return std::nan("");
  return std::stod(message.substr(at + 4));
}

TEST_P(AnyMethod, ABlowUpIsAnIntegrationFailureNamingMethodAndTime) {
  BlowUp system;
  auto integ = make(GetParam(), system, 1e-8, 1e-10, 1e-3);
  integ->reset(0.0, {1.0});
  testing::internal::CaptureStderr();
  std::string message;
  try {
    integ->advanceTo(2.0, nullptr);
  } catch (const IntegrationFailure& e) {
    message = e.what();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  ASSERT_FALSE(message.empty()) << "no IntegrationFailure";
  EXPECT_NE(message.find(toString(GetParam())), std::string::npos) << message;
  const double t = timeIn(message);
  EXPECT_GT(t, 0.9) << message;
  EXPECT_LT(t, 1.05) << message;
}

TEST(Failure, TheBlowUpMessageCheckRejectsAMessageWithoutTime) {
  // The twin of the message checks: a message that names no time gives NaN, failing both
  // bounds.
  const double t = timeIn("cvode-bdf: integration failed");
  EXPECT_FALSE(t > 0.9 && t < 1.05);
}

// ---------------------------------------------------------------------------------------
// 6b. cvode-bdf with the system's Jacobian

// x'' = −ω² x − c x' with c = 1e4 s⁻¹ (overdamped: modes ≈ −c and −ω²/c), with its Jacobian
// exact, missing the stiff damping term, or absent (CVODE's difference quotients).
class StiffDamper : public OdeSystem {
 public:
  enum class Jacobian { Exact, MissingDamping, None };
  explicit StiffDamper(Jacobian jacobian) : jacobian_(jacobian) {}
  int size() const override { return 2; }
  void derivative(double, const double* y, double* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -kW * kW * y[0] - kC * y[1];
  }
  bool hasJacobian() const override { return jacobian_ != Jacobian::None; }
  void jacobian(double, const double*, double* jac) override {  // column-major 2×2
    jac[1] = -kW * kW;                                          // ∂ẋ₂/∂x₁
    jac[2] = 1.0;                                               // ∂ẋ₁/∂x₂
    jac[3] = jacobian_ == Jacobian::Exact ? -kC : 0.0;          // ∂ẋ₂/∂x₂
  }
  // From (1, 0) at t = 0: x = (λ₂ e^{λ₁t} − λ₁ e^{λ₂t}) / (λ₂ − λ₁).
  static double exactX(double t) {
    const double d = std::sqrt(kC * kC - 4 * kW * kW);
    const double l1 = 0.5 * (-kC + d), l2 = 0.5 * (-kC - d);
    return (l2 * std::exp(l1 * t) - l1 * std::exp(l2 * t)) / (l2 - l1);
  }
  static constexpr double kW = 2.0 * 3.141592653589793, kC = 1e4;

 private:
  Jacobian jacobian_;
};

struct StiffRun {
  double error;
  Statistics stats;
};
StiffRun runStiffBdf(StiffDamper::Jacobian jacobian) {
  StiffDamper system(jacobian);
  auto integ = make(Method::CvodeBdf, system, 1e-8, 1e-10);
  integ->reset(0.0, kY0);
  double err = 0.0;
  for (int k = 1; k <= 10; ++k) {
    const double t = 0.1 * k;
    err = std::max(err, std::abs(integ->advanceTo(t, nullptr)[0] - StiffDamper::exactX(t)));
  }
  return {err, integ->statistics()};
}

// The system's Jacobian replaces the difference quotients (size() evaluations of f each): the
// same accuracy with fewer evaluations.
TEST(BdfJacobian, TheSystemsJacobianSavesTheDifferenceQuotientsAtTheSameAccuracy) {
  const StiffRun exact = runStiffBdf(StiffDamper::Jacobian::Exact);
  const StiffRun quotients = runStiffBdf(StiffDamper::Jacobian::None);
  EXPECT_LE(exact.error, 1e-6);
  EXPECT_LE(quotients.error, 1e-6);
  EXPECT_LT(exact.stats.rhs_evaluations, quotients.stats.rhs_evaluations);
}

// The twin: a Jacobian without the stiff term leaves Newton a fixed-point iteration that
// converges only for steps below ~1/c, so CVODE pays in steps: the Jacobian is really used.
TEST(BdfJacobian, AJacobianMissingTheStiffTermCostsManyMoreSteps) {
  const StiffRun exact = runStiffBdf(StiffDamper::Jacobian::Exact);
  const StiffRun missing = runStiffBdf(StiffDamper::Jacobian::MissingDamping);
  EXPECT_GT(missing.stats.steps, 5 * exact.stats.steps)
      << missing.stats.steps << " against " << exact.stats.steps;
}

// ---------------------------------------------------------------------------------------
// 6c. The second-order Newton solver (integrators/second_order_newton.h)

// J = [[0, I, 0], [W Dq, W Dqd, 0], [0, 0, 0]], size×size column-major, with n positions, W
// symmetric positive definite (an inverse mass matrix), Dq and Dqd diagonal (passive-torque
// slopes): the closed loop's friction Jacobian.
Eigen::MatrixXd secondOrderJacobian(int size, int n, unsigned seed) {
  std::srand(seed);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd W = (R * R.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n)).inverse();
  const Eigen::VectorXd dq = -50.0 * Eigen::VectorXd::Random(n).cwiseAbs();
  const Eigen::VectorXd dqd = -100.0 * Eigen::VectorXd::Random(n).cwiseAbs();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(size, size);
  J.block(0, n, n, n).setIdentity();
  J.block(n, 0, n, n) = W * dq.asDiagonal();
  J.block(n, n, n, n) = W * dqd.asDiagonal();
  return J;
}

// The Newton matrix A = I − γJ as CVODE and ARKStep form it: the Jacobian, then A ← −γA + I.
SecondOrderMatrix newtonMatrix(const Eigen::MatrixXd& J, int n, double gamma) {
  SecondOrderMatrix A(static_cast<int>(J.rows()), n);
  A.setZero();
  A.assignJacobian(J.data());
  A.scaleAddIdentity(-gamma);
  return A;
}

double relativeError(const Eigen::VectorXd& x, const Eigen::VectorXd& reference) {
  return (x - reference).norm() / reference.norm();
}

// x from the structured solver for A x = b.
Eigen::VectorXd structuredSolve(const SecondOrderMatrix& A, const Eigen::VectorXd& b) {
  SecondOrderNewtonSolver solver(A.positions());
  EXPECT_TRUE(solver.factor(A));
  Eigen::VectorXd x = b;
  solver.solve(x.data());
  return x;
}

// The closed loop's shape (7 joints, 8 budget quadratures) at γ from a small step to a large
// one: the blocks form I − γJ, and the solution is a dense LU's of I − γJ, to rounding.
TEST(SecondOrderNewton, SolvesAsTheDenseLuOnAMatrixOfThatStructure) {
  const int n = 7, size = 22;
  const Eigen::MatrixXd J = secondOrderJacobian(size, n, 11);
  for (const double gamma : {1e-6, 1e-4, 1e-2, 1.0}) {
    const Eigen::MatrixXd dense = Eigen::MatrixXd::Identity(size, size) - gamma * J;
    const SecondOrderMatrix A = newtonMatrix(J, n, gamma);
    EXPECT_LT((A.dense() - dense).cwiseAbs().maxCoeff(), 1e-15 * (1.0 + gamma * 1e4));
    const Eigen::VectorXd b = Eigen::VectorXd::Random(size);
    const Eigen::VectorXd x = structuredSolve(A, b);
    EXPECT_LT(relativeError(x, dense.fullPivLu().solve(b)), 1e-12) << "gamma " << gamma;
    EXPECT_LT((dense * x - b).norm() / b.norm(), 1e-12) << "gamma " << gamma;
  }
  // A copy rescaled again (CVODE's saved Jacobian at a new γ) is the matrix of the new γ.
  SecondOrderMatrix A(size, n);
  A.setZero();
  A.assignJacobian(J.data());
  SecondOrderMatrix saved = A;
  saved.scaleAddIdentity(-0.3);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(size);
  EXPECT_LT(relativeError(structuredSolve(saved, b),
                          (Eigen::MatrixXd::Identity(size, size) - 0.3 * J).fullPivLu().solve(b)),
            1e-12);
}

// The twin: a solution for another γ (the matrix a step later) is far from the dense LU's, so
// agreement above is not automatic.
TEST(SecondOrderNewton, TheDenseComparisonDetectsAnotherGamma) {
  const int n = 7, size = 22;
  const Eigen::MatrixXd J = secondOrderJacobian(size, n, 11);
  const Eigen::MatrixXd dense = Eigen::MatrixXd::Identity(size, size) - 1e-2 * J;
  const Eigen::VectorXd b = Eigen::VectorXd::Random(size);
  EXPECT_GT(
      relativeError(structuredSolve(newtonMatrix(J, n, 1.0001e-2), b), dense.fullPivLu().solve(b)),
      1e-8);
}

// A Jacobian without the structure is refused, naming the entry; the structured one is not.
TEST(SecondOrderNewton, RefusesAJacobianWithoutTheStructure) {
  const int n = 7, size = 22;
  const Eigen::MatrixXd J = secondOrderJacobian(size, n, 5);
  SecondOrderMatrix A(size, n);
  EXPECT_NO_THROW(A.assignJacobian(J.data()));
  const auto refused = [&](int row, int col, double value) {
    Eigen::MatrixXd broken = J;
    broken(row, col) = value;
    try {
      A.assignJacobian(broken.data());
    } catch (const std::logic_error& e) {
      return std::string(e.what()).find("J(" + std::to_string(row) + ", " + std::to_string(col) +
                                        ")") != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused(n + 1, 2 * n + 3, 1e-9));  // a velocity depending on a quadrature
  EXPECT_TRUE(refused(2 * n + 3, n + 1, 1e-9));  // a quadrature depending on a velocity
  EXPECT_TRUE(refused(2, 4, 1e-9));              // a position's rate depending on a position
  EXPECT_TRUE(refused(3, n + 3, 0.5));           // dq/dt = v not the identity
  EXPECT_TRUE(refused(3, n + 4, 1e-9));
  EXPECT_THROW(SecondOrderMatrix(size, 12), std::logic_error);           // 2n > size
  EXPECT_THROW(SecondOrderNewtonSolver(6).factor(A), std::logic_error);  // another n
}

// x'' = −ω² x − c x' (StiffDamper's) with a quadrature w' = x'²: the Jacobian
// [[0, 1, 0], [−ω², −c, 0], [0, 0, 0]] declared second order (n = 1), or not (the dense LU).
// `coupled` puts ∂w'/∂x' = 2x' in the Jacobian while still declaring the structure.
class StiffDamperWithQuadrature : public OdeSystem {
 public:
  StiffDamperWithQuadrature(bool declared, bool coupled) : declared_(declared), coupled_(coupled) {}
  int size() const override { return 3; }
  void derivative(double, const double* y, double* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -kW * kW * y[0] - kC * y[1];
    ydot[2] = y[1] * y[1];
  }
  bool hasJacobian() const override { return true; }
  int secondOrderJacobian() const override { return declared_ ? 1 : 0; }
  void jacobian(double, const double* y, double* jac) override {  // column-major 3×3
    jac[1] = -kW * kW;
    jac[3] = 1.0;
    jac[4] = -kC;
    if (coupled_) jac[5] = 2.0 * y[1];
  }
  static constexpr double kW = StiffDamper::kW, kC = StiffDamper::kC;

 private:
  bool declared_, coupled_;
};

std::vector<double> runDamperWithQuadrature(bool declared, bool coupled, Statistics* stats) {
  StiffDamperWithQuadrature system(declared, coupled);
  auto integ = make(Method::CvodeBdf, system, 1e-8, 1e-10);
  integ->reset(0.0, {1.0, 0.0, 0.0});
  std::vector<double> y;
  for (int k = 1; k <= 10; ++k) y = integ->advanceTo(0.1 * k, nullptr);
  if (stats) *stats = integ->statistics();
  return y;
}

// cvode-bdf with the structured solver takes the steps the dense LU takes, to rounding.
TEST(SecondOrderNewton, CvodeBdfWithItAgreesWithTheDenseLu) {
  Statistics structured, dense;
  const std::vector<double> a = runDamperWithQuadrature(true, false, &structured);
  const std::vector<double> b = runDamperWithQuadrature(false, false, &dense);
  EXPECT_LT(maxAbsDiff(a, b), 1e-12);
  EXPECT_NEAR(a[0], StiffDamper::exactX(1.0), 1e-6);
  EXPECT_NEAR(static_cast<double>(structured.steps), static_cast<double>(dense.steps),
              0.02 * dense.steps);
}

// The twin: a system that declares the structure with a Jacobian that breaks it is refused by
// a logic error out of the integration, not solved wrongly.
TEST(SecondOrderNewton, CvodeBdfRefusesAJacobianThatBreaksTheDeclaredStructure) {
  EXPECT_NO_THROW(runDamperWithQuadrature(false, true, nullptr));  // dense: fine
  try {
    runDamperWithQuadrature(true, true, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("SecondOrderMatrix: the Jacobian is not"),
              std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// 7. Names and the factory

TEST(Names, RoundTripAndErrorControl) {
  for (Method m : {Method::CvodeBdf, Method::CvodeAdams, Method::ArkodeErk, Method::SimbodyRkm,
                   Method::SimbodyCpodes, Method::Rk4}) {
    EXPECT_EQ(ecpd::integrators::methodFromString(toString(m)), m);
    EXPECT_EQ(ecpd::integrators::isErrorControlled(m), m != Method::Rk4);
  }
  EXPECT_EQ(toString(Method::CvodeBdf), "cvode-bdf");
  EXPECT_EQ(toString(Method::Rk4), "rk4");
}

TEST(Names, ABadNameIsAnInputErrorListingTheValidNames) {
  try {
    ecpd::integrators::methodFromString("cvode");
    FAIL() << "no InputError";
  } catch (const ecpd::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'cvode'"), std::string::npos) << what;
    for (const char* name :
         {"cvode-bdf", "cvode-adams", "arkode-erk", "simbody-rkm", "simbody-cpodes", "rk4"}) {
      EXPECT_NE(what.find(name), std::string::npos) << name << " missing in: " << what;
    }
  }
}

TEST(Factory, SimbodyMethodsNeedThePlantAndRk4NeedsAStep) {
  Oscillator osc(kOmega, kZeta);
  for (Method m : {Method::SimbodyRkm, Method::SimbodyCpodes}) {
    try {
      make(m, osc, 1e-8, 1e-10);
      ADD_FAILURE() << "no exception for " << toString(m);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("plant"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(make(Method::Rk4, osc, 1e-8, 1e-10, 0.0), std::invalid_argument);
  EXPECT_THROW(make(Method::CvodeBdf, osc, -1.0, 1e-10), std::invalid_argument);
  EXPECT_EQ(make(Method::CvodeAdams, osc, 1e-8, 1e-10)->method(), Method::CvodeAdams);
}

// ---------------------------------------------------------------------------------------
// SUNDIALS 6.4 and Simbody's bundled SUNDIALS in one process.

TEST(SundialsIsolation, SundialsSixSymbolsAreNotExportedByTheProcess) {
  // Exported, the executable's N_V*/SUNContext* would interpose on libSimTKmath's old ones.
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "SUNContext_Create"), nullptr);
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "CVodeCreate"), nullptr);
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "ERKStepCreate"), nullptr);
  // Simbody's own N_VNew_Serial is what the process exports, from libSimTKmath.
  void* simbody_nvec = dlsym(RTLD_DEFAULT, "N_VNew_Serial");
  ASSERT_NE(simbody_nvec, nullptr);
  Dl_info info{};
  ASSERT_NE(dladdr(simbody_nvec, &info), 0);
  EXPECT_NE(std::string(info.dli_fname).find("SimTKmath"), std::string::npos) << info.dli_fname;
}

TEST(SundialsIsolation, SimbodyCpodesAndCvodeRunInOneProcess) {
  // A pendulum through Simbody's CPodes (its bundled SUNDIALS)...
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::UniformGravity gravity(forces, matter, SimTK::Vec3(0, -9.81, 0));
  SimTK::Body::Rigid bob(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(0)));
  SimTK::MobilizedBody::Pin pendulum(matter.updGround(), SimTK::Transform(), bob,
                                     SimTK::Transform(SimTK::Vec3(0, 1.0, 0)));
  SimTK::State state = system.realizeTopology();
  pendulum.setOneQ(state, 0, 0.3);
  system.realize(state, SimTK::Stage::Dynamics);
  const double e0 = system.calcEnergy(state);
  SimTK::CPodesIntegrator cpodes(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  cpodes.setAccuracy(1e-8);
  SimTK::TimeStepper stepper(system, cpodes);
  stepper.initialize(state);
  stepper.stepTo(2.0);
  SimTK::State end = cpodes.getState();
  system.realize(end, SimTK::Stage::Dynamics);
  EXPECT_DOUBLE_EQ(end.getTime(), 2.0);
  EXPECT_NEAR(system.calcEnergy(end), e0, 1e-5);
  // ...and the oscillator through CVODE (SUNDIALS 6.4), both variants.
  for (Method m : {Method::CvodeBdf, Method::CvodeAdams}) {
    Oscillator osc(kOmega, kZeta);
    auto integ = make(m, osc, 1e-10, 1e-12);
    integ->reset(0.0, kY0);
    EXPECT_LE(maxAbsDiff(integ->advanceTo(1.0, nullptr), osc.exact(1.0, 1.0, 0.0)), 1e-8);
  }
}

}  // namespace
}  // namespace ecpd::integrators
