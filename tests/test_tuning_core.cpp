// The generic Ipopt black-box tuner (tuning/black_box_tuner.h) on small analytic problems with
// known answers. Each property is paired with a negative twin showing the check can fail.
#include "tuning/black_box_tuner.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace {

using ecpd::tuning::BlackBoxProblem;
using ecpd::tuning::ConstraintSpec;
using ecpd::tuning::EvaluationRecord;
using ecpd::tuning::Parameter;
using ecpd::tuning::TunerOptions;
using ecpd::tuning::TuningResult;
using Vec = std::vector<double>;
using Measures = std::vector<Vec>;

// A problem assembled from lambdas. By default the objective is the sum of every case's first
// measure and the constraints are the remaining measures of case 0. It records every x it is
// asked for and the threads that asked.
class LambdaProblem : public BlackBoxProblem {
 public:
  using CaseFn = std::function<Vec(const Vec&, std::size_t)>;
  LambdaProblem(std::size_t cases, CaseFn fn) : cases_(cases), fn_(std::move(fn)) {}

  std::function<double(const Vec&, const Measures&)> objective_fn = [](const Vec&,
                                                                       const Measures& m) {
    double f = 0;
    for (const Vec& v : m) f += v.at(0);
    return f;
  };
  std::function<Vec(const Vec&, const Measures&)> constraints_fn =
      [](const Vec&, const Measures& m) { return Vec(m.at(0).begin() + 1, m.at(0).end()); };
  std::chrono::microseconds delay{0};  // makes jobs long enough to spread over threads

  std::size_t caseCount() const override { return cases_; }
  Vec evaluateCase(const Vec& x, std::size_t k) const override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      seen_.push_back(x);
      threads_.insert(std::this_thread::get_id());
    }
    if (delay.count() > 0) std::this_thread::sleep_for(delay);
    return fn_(x, k);
  }
  double objective(const Vec& x, const Measures& m) const override { return objective_fn(x, m); }
  Vec constraints(const Vec& x, const Measures& m) const override { return constraints_fn(x, m); }

  std::vector<Vec> seen() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }
  std::size_t threadCount() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return threads_.size();
  }

 private:
  std::size_t cases_;
  CaseFn fn_;
  mutable std::mutex mutex_;
  mutable std::vector<Vec> seen_;
  mutable std::set<std::thread::id> threads_;
};

double sq(double v) { return v * v; }

// min (x-3)^2 + (y-2)^2 s.t. x + y <= upper, one case.
LambdaProblem constrainedQuadratic() {
  return LambdaProblem(1, [](const Vec& x, std::size_t) {
    return Vec{sq(x[0] - 3) + sq(x[1] - 2), x[0] + x[1]};
  });
}
const std::vector<Parameter> kTwoParams = {{"x", -10, 10, 0}, {"y", -10, 10, 0}};

bool bitEqual(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool bitEqual(const Vec& a, const Vec& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!bitEqual(a[i], b[i])) return false;
  return true;
}
bool sameEvaluations(const std::vector<EvaluationRecord>& a,
                     const std::vector<EvaluationRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!bitEqual(a[i].x, b[i].x) || !bitEqual(a[i].objective, b[i].objective) ||
        !bitEqual(a[i].constraints, b[i].constraints) || a[i].purpose != b[i].purpose ||
        a[i].iteration != b[i].iteration)
      return false;
  return true;
}

// 1. Unconstrained, split into one case per term: the objective must combine both.
TEST(TuningCore, UnconstrainedQuadraticOverTwoCases) {
  LambdaProblem p(2, [](const Vec& x, std::size_t k) {
    return k == 0 ? Vec{sq(x[0] - 3)} : Vec{10 * sq(x[1] + 1)};
  });
  const TuningResult r = ecpd::tuning::tune(p, kTwoParams, {});
  EXPECT_TRUE(r.success) << r.status << ": " << r.message;
  EXPECT_EQ(r.status, "Solve_Succeeded");
  EXPECT_NEAR(r.x_final[0], 3, 1e-5);
  EXPECT_NEAR(r.x_final[1], -1, 1e-5);
  EXPECT_NEAR(r.objective_final, 0, 1e-9);
  EXPECT_NEAR(r.x_best[1], -1, 1e-5);
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(r.history.size(), static_cast<std::size_t>(r.iterations) + 1);  // iterations 0..N
  // Every evaluated point costs all (two) cases, and each point is evaluated once.
  EXPECT_EQ(r.case_evaluations, 2 * r.evaluations.size());
  EXPECT_EQ(p.seen().size(), r.case_evaluations);

  // Negative twin: an objective that ignores case 1 leaves y where it started.
  p.objective_fn = [](const Vec&, const Measures& m) { return m[0][0]; };
  const TuningResult ignored = ecpd::tuning::tune(p, kTwoParams, {});
  EXPECT_NEAR(ignored.x_final[0], 3, 1e-5);
  EXPECT_GT(std::abs(ignored.x_final[1] + 1), 0.5);
}

// 2. An active inequality constraint.
TEST(TuningCore, ConstrainedQuadraticHasActiveConstraint) {
  const LambdaProblem p = constrainedQuadratic();
  const TuningResult r = ecpd::tuning::tune(p, kTwoParams, {{"x+y", 4}});
  EXPECT_TRUE(r.success) << r.status << ": " << r.message;
  EXPECT_NEAR(r.x_final[0], 2.5, 1e-5);
  EXPECT_NEAR(r.x_final[1], 1.5, 1e-5);
  ASSERT_EQ(r.constraints_final.size(), 1u);
  EXPECT_NEAR(r.constraints_final[0], 4, 1e-6);  // active
  EXPECT_NEAR(r.x_best[0], 2.5, 1e-5);
  EXPECT_NEAR(r.objective_best, 0.5, 1e-5);

  // Negative twin: with a loose bound the constraint is inactive and the optimum is (3, 2).
  const TuningResult loose = ecpd::tuning::tune(p, kTwoParams, {{"x+y", 10}});
  EXPECT_TRUE(loose.success);
  EXPECT_NEAR(loose.x_final[0], 3, 1e-5);
  EXPECT_LT(loose.constraints_final[0], 10 - 1);
}

// 3. Optimum on a bound; the finite-difference stencil must stay inside the box.
TEST(TuningCore, BoundActiveOptimumStencilStaysInBox) {
  LambdaProblem p(1, [](const Vec& x, std::size_t) { return Vec{sq(x[0] - 5)}; });
  const Parameter param{"x", 0, 2, 1};
  const TunerOptions options;
  const TuningResult r = ecpd::tuning::tune(p, {param}, {});
  EXPECT_TRUE(r.success) << r.status << ": " << r.message;
  EXPECT_NEAR(r.x_final[0], 2, 1e-5);
  double highest = -1;
  for (const Vec& x : p.seen()) {
    EXPECT_GE(x[0], 0.0);
    EXPECT_LE(x[0], 2.0);
    highest = std::max(highest, x[0]);
  }
  EXPECT_GT(highest, 2 - 1e-6);  // the stencil did reach the bound

  // Negative twin: an unshifted stencil around the result would have left the box.
  const double h =
      ecpd::tuning::centralDifferenceStep(param, r.x_final[0], options.function_relative_error);
  EXPECT_GT(r.x_final[0] + h, 2.0);
}

// 4. Contradictory constraints x <= 1 and x >= 2.
TEST(TuningCore, InfeasibleProblemIsReported) {
  LambdaProblem p(1, [](const Vec& x, std::size_t) { return Vec{sq(x[0]), x[0], -x[0]}; });
  const std::vector<Parameter> params = {{"x", -10, 10, 0}};
  const TuningResult r = ecpd::tuning::tune(p, params, {{"x<=1", 1}, {"x>=2", -2}});
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "Infeasible_Problem_Detected") << r.message;
  EXPECT_FALSE(r.message.empty());
  ASSERT_EQ(r.x_best.size(), 1u);
  // The least infeasible points lie between the two bounds, with violation 0.5 at best.
  EXPECT_GE(r.x_best[0], 1 - 1e-3);
  EXPECT_LE(r.x_best[0], 2 + 1e-3);
  ASSERT_EQ(r.constraints_best.size(), 2u);
  const double violation = std::max(r.constraints_best[0] - 1, r.constraints_best[1] + 2);
  EXPECT_GE(violation, 0.5 - 1e-12);  // no point does better than the midpoint 1.5
  EXPECT_LT(violation, 1.0);          // ... and the start (x = 0, violation 2) was improved on
  EXPECT_NE(r.message.find("violates a constraint"), std::string::npos) << r.message;

  // Negative twin: x <= 1 and x >= 0.5 is feasible.
  const TuningResult ok = ecpd::tuning::tune(p, params, {{"x<=1", 1}, {"x>=0.5", -0.5}});
  EXPECT_TRUE(ok.success) << ok.status << ": " << ok.message;
  EXPECT_NEAR(ok.x_final[0], 0.5, 1e-5);
}

// 5. The iteration limit.
TEST(TuningCore, IterationLimitIsReported) {
  const LambdaProblem p = constrainedQuadratic();
  TunerOptions options;
  options.max_iterations = 1;
  const TuningResult r = ecpd::tuning::tune(p, kTwoParams, {{"x+y", 4}}, options);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(r.iterations, 1);
  EXPECT_NE(r.message.find("iteration limit"), std::string::npos) << r.message;

  // Negative twin: the same problem needs more than one iteration but fewer than the default.
  const TuningResult full = ecpd::tuning::tune(p, kTwoParams, {{"x+y", 4}});
  EXPECT_TRUE(full.success);
  EXPECT_GT(full.iterations, 1);
}

// 6. Bit-identical results whatever the thread count.
TEST(TuningCore, DeterministicAcrossThreadCounts) {
  auto make = [] {
    auto p = std::make_unique<LambdaProblem>(3, [](const Vec& x, std::size_t k) {
      const double w = 1.0 + static_cast<double>(k);
      return Vec{
          w * sq(x[0] - 1 - 0.1 * static_cast<double>(k)) + std::exp(0.3 * x[1]) + sq(x[1] - 2) / w,
          std::sin(x[0]) + x[1] * x[1]};
    });
    p->constraints_fn = [](const Vec&, const Measures& m) {
      double worst = 0;
      for (const Vec& v : m) worst = std::max(worst, v[1]);
      return Vec{m[0][1] + m[1][1] + m[2][1], worst};
    };
    p->delay = std::chrono::microseconds(100);
    return p;
  };
  const std::vector<ConstraintSpec> cons = {{"sum", 6}, {"worst", 2.5}};
  TunerOptions one, four;
  one.threads = 1;
  four.threads = 4;
  const auto p1 = make(), p4 = make();
  const TuningResult r1 = ecpd::tuning::tune(*p1, kTwoParams, cons, one);
  const TuningResult r4 = ecpd::tuning::tune(*p4, kTwoParams, cons, four);
  EXPECT_TRUE(r1.success) << r1.status << ": " << r1.message;
  EXPECT_EQ(p1->threadCount(), 1u);
  EXPECT_GT(p4->threadCount(), 1u);  // the parallel run really was parallel
  EXPECT_EQ(r1.status, r4.status);
  EXPECT_TRUE(bitEqual(r1.x_final, r4.x_final));
  EXPECT_TRUE(bitEqual(r1.x_best, r4.x_best));
  EXPECT_TRUE(bitEqual(r1.objective_final, r4.objective_final));
  EXPECT_EQ(r1.case_evaluations, r4.case_evaluations);
  EXPECT_EQ(r1.iterations, r4.iterations);
  EXPECT_TRUE(sameEvaluations(r1.evaluations, r4.evaluations));

  // Negative twin: the comparison does see a change (here a different finite-difference step).
  TunerOptions other = four;
  other.function_relative_error = 1e-7;
  const auto p7 = make();
  const TuningResult r7 = ecpd::tuning::tune(*p7, kTwoParams, cons, other);
  EXPECT_FALSE(sameEvaluations(r1.evaluations, r7.evaluations));
  EXPECT_FALSE(bitEqual(r1.x_final, r7.x_final));
}

// Deterministic "noise" in [-1, 1] from the bits of x (splitmix64).
double noise(double x) {
  std::uint64_t z;
  std::memcpy(&z, &x, sizeof z);
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return 2.0 * static_cast<double>(z >> 11) / static_cast<double>(1ULL << 53) - 1.0;
}

// 7. The step: its value, the shifted stencil, and why cbrt rather than sqrt.
TEST(TuningCore, CentralDifferenceStep) {
  const double eps = 1e-8;
  const double c = std::cbrt(3 * eps);
  const Parameter p{"p", -10, 10, 0, 1};
  EXPECT_DOUBLE_EQ(ecpd::tuning::centralDifferenceStep(p, 2.0, eps), c * 2.0);  // relative to |x|
  EXPECT_DOUBLE_EQ(ecpd::tuning::centralDifferenceStep(p, 0.5, eps), c * 1.0);  // floored by scale
  const Parameter big{"big", -1e4, 1e4, 0, 100};
  EXPECT_DOUBLE_EQ(ecpd::tuning::centralDifferenceStep(big, 3.0, eps), c * 100);

  // Centred in the interior, shifted (same width) at the bounds.
  const double h = c * 1.0;
  auto s = ecpd::tuning::centralDifferenceStencil(p, 3.0, eps);
  const double h3 = c * 3.0;
  EXPECT_DOUBLE_EQ(s.minus, 3.0 - h3);
  EXPECT_DOUBLE_EQ(s.plus, 3.0 + h3);
  s = ecpd::tuning::centralDifferenceStencil(p, -10.0, eps);
  const double h10 = c * 10.0;
  EXPECT_DOUBLE_EQ(s.minus, -10.0);
  EXPECT_NEAR(s.plus, -10.0 + 2 * h10, 1e-15);
  s = ecpd::tuning::centralDifferenceStencil(p, 10.0 - 0.5 * h10, eps);
  EXPECT_DOUBLE_EQ(s.plus, 10.0);
  EXPECT_GE(s.minus, 10.0 - 2 * h10 - 1e-12);
  EXPECT_NEAR(s.plus - s.minus, 2 * c * (10.0 - 0.5 * h10), 1e-12);
  // Negative twin of the shift: the plain stencil would have left the box.
  EXPECT_GT(10.0 - 0.5 * h10 + h10, 10.0);

  // A box narrower than 2h: h shrinks to half the box.
  const Parameter narrow{"n", 0, 1e-4, 0, 1};
  EXPECT_DOUBLE_EQ(ecpd::tuning::centralDifferenceStep(narrow, 0.0, eps), 5e-5);
  s = ecpd::tuning::centralDifferenceStencil(narrow, 0.0, eps);
  EXPECT_DOUBLE_EQ(s.minus, 0.0);
  EXPECT_DOUBLE_EQ(s.plus, 1e-4);
  EXPECT_GT(h, 1e-4);  // ... which the unshrunk step would not fit

  // The step choice: f = sin(x) (1 + eps * noise). Central-difference error <= h^2/6 + eps/h
  // (|f'''| <= 1, |f| <= 1), about 4.8e-6 for h = cbrt(3 eps). The forward-difference-sized step
  // sqrt(eps) = 1e-4 has a negligible truncation error but a noise error up to eps/h = 1e-4.
  auto f = [eps](double x) { return std::sin(x) * (1 + eps * noise(x)); };
  auto worstError = [&](double step) {
    double worst = 0;
    for (int i = 0; i < 200; ++i) {
      const double x = -0.9 + 1.8 * i / 199.0;
      worst = std::max(worst, std::abs((f(x + step) - f(x - step)) / (2 * step) - std::cos(x)));
    }
    return worst;
  };
  const double bound = 1e-5;
  EXPECT_LT(worstError(ecpd::tuning::centralDifferenceStep(p, 0.9, eps)), bound);
  EXPECT_GT(worstError(std::sqrt(eps)), bound);  // negative twin: the too-small step
}

// 8. A throwing case evaluation is reported, not propagated.
TEST(TuningCore, ThrowingEvaluationIsReported) {
  const std::string what = "integrator failed: step size underflow";
  LambdaProblem p(2, [&](const Vec& x, std::size_t k) -> Vec {
    if (k == 1) throw std::runtime_error(what);
    return Vec{sq(x[0] - 3)};
  });
  const std::vector<Parameter> params = {{"x", -10, 10, 0}};
  TuningResult r;
  ASSERT_NO_THROW(r = ecpd::tuning::tune(p, params, {}));
  EXPECT_FALSE(r.success);
  // Ipopt 3.11 reports a failed evaluation at its starting point this way.
  EXPECT_EQ(r.status, "Invalid_Number_Detected");
  EXPECT_NE(r.message.find(what), std::string::npos) << r.message;
  EXPECT_TRUE(std::isnan(r.objective_start));

  // Failing only beyond x = 2.5: Ipopt backtracks; whatever it ends with, nothing escapes and
  // the best point is one that could be evaluated.
  LambdaProblem partial(1, [&](const Vec& x, std::size_t) -> Vec {
    if (x[0] > 2.5) throw std::runtime_error(what);
    return Vec{sq(x[0] - 3)};
  });
  ASSERT_NO_THROW(r = ecpd::tuning::tune(partial, params, {}));
  EXPECT_LE(r.x_best[0], 2.5);
  if (!r.success) {
    EXPECT_NE(r.message.find(what), std::string::npos) << r.message;
  }

  // Negative twin: without the throw the same problem succeeds and the message is clean.
  LambdaProblem fine(2, [](const Vec& x, std::size_t) { return Vec{sq(x[0] - 3)}; });
  ASSERT_NO_THROW(r = ecpd::tuning::tune(fine, params, {}));
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.message.find(what), std::string::npos);
}

// 9. Bad inputs.
TEST(TuningCore, BadInputsThrow) {
  const LambdaProblem p = constrainedQuadratic();
  const std::vector<ConstraintSpec> cons = {{"x+y", 4}};
  auto withParams = [&](std::vector<Parameter> params) {
    TunerOptions o;
    o.max_iterations = 0;
    return [&p, &cons, params, o] { ecpd::tuning::tune(p, params, cons, o); };
  };
  EXPECT_THROW(withParams({{"x", -10, 10, 11}, {"y", -10, 10, 0}})(),
               std::invalid_argument);  // start outside
  EXPECT_THROW(withParams({{"x", 1, -1, 0}, {"y", -10, 10, 0}})(),
               std::invalid_argument);  // lower > upper
  EXPECT_THROW(withParams({{"x", -10, 10, std::nan("")}, {"y", -10, 10, 0}})(),
               std::invalid_argument);
  EXPECT_THROW(withParams({})(), std::invalid_argument);  // no parameters
  EXPECT_THROW(ecpd::tuning::tune(p, kTwoParams, {}),
               std::invalid_argument);  // problem gives 1 constraint
  try {
    withParams({{"x", 1, -1, 0}, {"y", -10, 10, 0}})();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
  // Negative twin: valid inputs (start on a bound is inside) do not throw.
  EXPECT_NO_THROW(withParams({{"x", -10, 10, 10}, {"y", -10, 10, 0}})());
}

// 10. The wall-time limit stops the solve at the first iteration callback.
TEST(TuningCore, WallTimeLimitStops) {
  const LambdaProblem p = constrainedQuadratic();
  TunerOptions options;
  options.max_wall_s = 0;
  const TuningResult r = ecpd::tuning::tune(p, kTwoParams, {{"x+y", 4}}, options);
  EXPECT_EQ(r.status, "User_Requested_Stop");
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("wall-time limit"), std::string::npos) << r.message;
  EXPECT_EQ(r.history.size(), 1u);

  // Negative twin: the default limit lets it finish.
  const TuningResult full = ecpd::tuning::tune(p, kTwoParams, {{"x+y", 4}});
  EXPECT_EQ(full.status, "Solve_Succeeded");
}

}  // namespace
