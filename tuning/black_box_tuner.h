#pragma once
// Generic black-box parameter tuner on top of Ipopt (interior point, limited-memory BFGS).
//
// The tuned function is a black box (typically a set of simulations), so Ipopt gets its
// derivatives from central finite differences computed here, in parallel. This header knows
// nothing about Ipopt (the TNLP adapter lives in black_box_tuner.cpp) and nothing about the
// rest of the project: scenario wiring is layered on top by implementing BlackBoxProblem.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace ecpd::tuning {

// One tuned parameter with its box. scale is the parameter's typical magnitude: the
// finite-difference step is relative to max(|x|, scale), so that a parameter whose value is
// near zero still gets a step of a sensible size.
struct Parameter {
  std::string name;
  double lower, upper, start;
  double scale = 1;
};

// One inequality constraint: value c_k(x) <= upper (there is no lower bound).
struct ConstraintSpec {
  std::string name;
  double upper;
};

// The problem is split into independent "cases" (e.g. one simulation per training scenario) so
// that the tuner can run (point, case) jobs in parallel. evaluateCase must be thread-safe and
// deterministic: the tuner's result is then bit-identical whatever the thread count.
// Any of the four functions may throw (e.g. a numerical failure in a simulation); the tuner
// treats that as a failed evaluation (Ipopt backtracks or stops) and reports the message.
class BlackBoxProblem {
 public:
  virtual ~BlackBoxProblem() = default;
  virtual std::size_t caseCount() const = 0;
  // Any per-case measures (e.g. cost, peak torque); only objective()/constraints() read them.
  virtual std::vector<double> evaluateCase(const std::vector<double>& x, std::size_t k) const = 0;
  // Combine the per-case measures (measures[k] = evaluateCase(x, k)) into the objective and the
  // constraint values. They must be smooth functions of the measures: Ipopt differentiates them
  // through finite differences. Called on the tuner's thread only.
  virtual double objective(const std::vector<double>& x,
                           const std::vector<std::vector<double>>& measures) const = 0;
  virtual std::vector<double> constraints(
      const std::vector<double>& x, const std::vector<std::vector<double>>& measures) const = 0;
};

struct TunerOptions {
  int max_iterations = 30;
  // Enforced through Ipopt's intermediate_callback, i.e. checked once per iteration: Ipopt 3.11's
  // max_cpu_time counts CPU time, which with parallel evaluations runs faster than the clock.
  double max_wall_s = 120;
  unsigned threads = 0;  // 0 = std::thread::hardware_concurrency()
  // Relative accuracy of one case evaluation (e.g. the integrator's rtol). It sets the
  // finite-difference step; see centralDifferenceStep().
  double function_relative_error = 1e-8;
  double tolerance = 1e-6;             // Ipopt tol
  double constraint_tolerance = 1e-6;  // Ipopt constr_viol_tol; also the feasibility test of x_best
  int print_level = 0;                 // Ipopt print_level (Ipopt's banner is always suppressed)
  // Scale each parameter by its box width and each constraint by its bound (Ipopt's
  // user-scaling), so that parameters of different magnitudes weigh alike.
  bool scale_to_bounds = true;
  // Ipopt's "solved to acceptable level": stop when the optimality error stays under this for
  // acceptable_iterations iterations (0 = Ipopt's default, 1e-6). Finite-difference gradients
  // carry noise that keeps the optimality error from reaching a tight tol.
  double acceptable_tolerance = 0.0;
  int acceptable_iterations = 5;
  // Called after each Ipopt iteration (iteration number, objective) on the tuner's thread:
  // progress. Optional.
  std::function<void(int, double)> on_iteration;
};

// One evaluated point (all cases). objective is NaN and constraints empty if it failed.
struct EvaluationRecord {
  std::vector<double> x;
  double objective;
  std::vector<double> constraints;
  std::string
      purpose;  // "point" (a point Ipopt asked for) or "gradient" (a finite-difference stencil point)
  int iteration;  // the Ipopt iteration being computed: 0 until Ipopt reports iteration 0, then k + 1 after iteration k
};

struct IterationRecord {
  int iteration;
  double objective;
  double constraint_violation;  // Ipopt's inf_pr
  double wall_s;                // since tune() started
};

struct TuningResult {
  // Ipopt's ApplicationReturnStatus by name, e.g. "Solve_Succeeded", "Infeasible_Problem_Detected",
  // "Maximum_Iterations_Exceeded", "User_Requested_Stop" (the wall-time limit).
  std::string status;
  bool success = false;  // Solve_Succeeded or Solved_To_Acceptable_Level
  std::string message;   // one plain sentence: what happened and why
  // x_best: of all "point" evaluations, the feasible one (c_k <= upper + constraint_tolerance)
  // with the lowest objective; if none is feasible, the one with the least maximum violation.
  // It is what a caller should use when the solve did not succeed.
  std::vector<double> x_start, x_final, x_best;
  double objective_start = 0, objective_final = 0, objective_best = 0;
  std::vector<double> constraints_start, constraints_final, constraints_best;
  int iterations = 0;
  std::size_t case_evaluations = 0;  // evaluateCase calls
  double wall_s = 0;
  std::vector<EvaluationRecord> evaluations;
  std::vector<IterationRecord> history;
};

// Minimises problem.objective over the parameter box subject to constraints[k](x) <= upper.
// Throws std::invalid_argument for bad inputs (empty parameters, lower > upper, start outside
// its bounds, non-finite values, bad options, or a problem whose constraint count does not
// match `constraints`); every other failure is reported in the result.
TuningResult tune(const BlackBoxProblem& problem, const std::vector<Parameter>& parameters,
                  const std::vector<ConstraintSpec>& constraints, const TunerOptions& options = {});

// Exposed for testing. The half-width h of the central-difference stencil for parameter p at x:
// h = cbrt(3 eps_f) * max(|x|, scale), shrunk to half the box width if the box is narrower than 2h.
double centralDifferenceStep(const Parameter& p, double x, double function_relative_error);

// The two points of the stencil: {x - h, x + h}, shifted (same width 2h) so that both stay inside
// [lower, upper]. The derivative estimate is (f(plus) - f(minus)) / (plus - minus).
struct Stencil {
  double minus, plus;
};
Stencil centralDifferenceStencil(const Parameter& p, double x, double function_relative_error);

}  // namespace ecpd::tuning
