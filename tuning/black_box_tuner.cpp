#include "tuning/black_box_tuner.h"

#include "common/errors.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace ecpd::tuning {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Ipopt treats any bound <= nlp_lower_bound_inf (default -1e19) as "no bound".
constexpr double kNoLowerBound = -2e19;

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------------
// Evaluation of a batch of points: every (point, case) pair is an independent job. Jobs are
// handed out through an atomic counter, but each result goes into the slot of its index, and
// everything order-dependent (combining measures, recording, picking the first error) happens
// afterwards on the calling thread in index order. Hence the results do not depend on the
// thread count or on scheduling.
struct PointOutcome {
  bool ok = false;
  double objective = kNaN;
  std::vector<double> constraints;
  std::string error;  // why it failed
};

class Evaluator {
 public:
  Evaluator(const BlackBoxProblem& problem, std::size_t constraint_count, unsigned threads)
      : problem_(problem), cases_(problem.caseCount()), m_(constraint_count), threads_(threads) {}

  std::vector<PointOutcome> run(const std::vector<std::vector<double>>& points) {
    const std::size_t jobs = points.size() * cases_;
    std::vector<std::vector<double>> measures(jobs);
    std::vector<std::string> errors(jobs);
    std::vector<char> failed(jobs, 0), resource(jobs, 0);
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t j; (j = next.fetch_add(1)) < jobs;) {
        try {
          measures[j] = problem_.evaluateCase(points[j / cases_], j % cases_);
        } catch (
            const ResourceError& e) {  // a full disk is not this point's failure: the tuning stops
          failed[j] = 1;
          errors[j] = e.what();
          resource[j] = 1;
        } catch (const std::exception& e) {
          failed[j] = 1;
          errors[j] = e.what();
        } catch (...) {
          failed[j] = 1;
          errors[j] = "unknown exception";
        }
      }
    };
    const std::size_t n_threads = std::min<std::size_t>(threads_, jobs);
    if (n_threads <= 1) {
      work();
    } else {
      // The calling thread works too. Spawning per batch costs microseconds, nothing next to a
      // simulation, and avoids a persistent pool's shutdown and lifetime problems.
      std::vector<std::thread> pool;
      pool.reserve(n_threads - 1);
      for (std::size_t t = 1; t < n_threads; ++t) pool.emplace_back(work);
      work();
      for (auto& t : pool) t.join();
    }
    for (std::size_t j = 0; j < jobs; ++j)
      if (resource[j]) throw ResourceError(errors[j]);
    case_evaluations_ += jobs;

    std::vector<PointOutcome> out(points.size());
    for (std::size_t p = 0; p < points.size(); ++p) {
      PointOutcome& o = out[p];
      std::vector<std::vector<double>> point_measures(cases_);
      std::string error;
      for (std::size_t k = 0; k < cases_ && error.empty(); ++k) {
        const std::size_t j = p * cases_ + k;
        if (failed[j])
          error = "case " + std::to_string(k) + ": " + errors[j];
        else
          point_measures[k] = std::move(measures[j]);
      }
      if (error.empty()) {
        try {
          o.objective = problem_.objective(points[p], point_measures);
          o.constraints = problem_.constraints(points[p], point_measures);
          if (o.constraints.size() != m_)
            error = "constraints() returned " + std::to_string(o.constraints.size()) +
                    " values, expected " + std::to_string(m_);
          else if (!std::isfinite(o.objective))
            error = "the objective is not finite";
          else if (!std::all_of(o.constraints.begin(), o.constraints.end(),
                                [](double c) { return std::isfinite(c); }))
            error = "a constraint value is not finite";
        } catch (const std::exception& e) {
          error = std::string("combining the measures: ") + e.what();
        } catch (...) {
          error = "combining the measures: unknown exception";
        }
      }
      if (error.empty()) {
        o.ok = true;
      } else {
        o = PointOutcome{};
        o.error = std::move(error);
      }
    }
    return out;
  }

  std::size_t caseEvaluations() const { return case_evaluations_; }

 private:
  const BlackBoxProblem& problem_;
  std::size_t cases_;
  std::size_t m_;
  unsigned threads_;
  std::size_t case_evaluations_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Ipopt adapter. Ipopt calls eval_f, eval_g, eval_grad_f and eval_jac_g separately (and not
// always in the same order) for the same x, so every distinct x is evaluated once and its
// finite-difference batch once; both are cached on the exact x Ipopt passes.
class TunerNlp : public Ipopt::TNLP {
 public:
  TunerNlp(const BlackBoxProblem& problem, const std::vector<Parameter>& parameters,
           const std::vector<ConstraintSpec>& constraints, const TunerOptions& options,
           unsigned threads, Clock::time_point t0)
      : parameters_(parameters),
        constraints_(constraints),
        options_(options),
        t0_(t0),
        n_(parameters.size()),
        m_(constraints.size()),
        evaluator_(problem, m_, threads) {}

  // --- what tune() reads afterwards ---
  std::vector<EvaluationRecord> evaluations;
  std::vector<IterationRecord> history;
  std::vector<double> x_final;
  bool finalized = false;
  bool wall_limit_hit = false;
  std::string first_error;  // the first failed evaluation's message
  std::vector<double> first_error_x;

  std::size_t caseEvaluations() const { return evaluator_.caseEvaluations(); }

  // Evaluates (or looks up) a point. Used by tune() for the start and the final point too.
  const PointOutcome& point(const std::vector<double>& x) {
    auto it = points_.find(x);
    if (it != points_.end()) return it->second;
    PointOutcome o = std::move(evaluator_.run({inBox(x)}).front());
    record(inBox(x), o, "point");
    return points_.emplace(x, std::move(o)).first->second;
  }

  // --- TNLP ---
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(n_);
    m = static_cast<Ipopt::Index>(m_);
    nnz_jac_g = n * m;  // dense: every constraint may depend on every parameter
    nnz_h_lag = 0;      // limited-memory quasi-Newton
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (std::size_t i = 0; i < n_; ++i) {
      x_l[i] = parameters_[i].lower;
      x_u[i] = parameters_[i].upper;
    }
    for (std::size_t k = 0; k < m_; ++k) {
      g_l[k] = kNoLowerBound;
      g_u[k] = constraints_[k].upper;
    }
    return true;
  }

  // Ipopt's steps and tolerances are in x's units; parameters of very different magnitudes (α
  // ~10, β ~0.5) would weigh unevenly. Scale each to its box (and each constraint to its bound)
  // so that Ipopt works on O(1) quantities. Bounds stay in x's units.
  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index,
                              Ipopt::Number* x_scaling, bool& use_g_scaling, Ipopt::Index,
                              Ipopt::Number* g_scaling) override {
    obj_scaling = 1.0;
    use_x_scaling = true;
    for (std::size_t i = 0; i < n_; ++i) {
      const double width = parameters_[i].upper - parameters_[i].lower;
      x_scaling[i] = std::isfinite(width) && width > 0.0 ? 1.0 / width : 1.0;
    }
    use_g_scaling = true;
    for (std::size_t k = 0; k < m_; ++k) {
      const double bound = std::abs(constraints_[k].upper);
      g_scaling[k] = std::isfinite(bound) && bound > 1e-12 ? 1.0 / bound : 1.0;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;  // no warm start of multipliers
    for (std::size_t i = 0; i < n_; ++i) x[i] = parameters_[i].start;
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    const PointOutcome& o = point(toVector(x));
    if (!o.ok) return false;
    obj_value = o.objective;
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    const PointOutcome& o = point(toVector(x));
    if (!o.ok) return false;
    std::copy(o.constraints.begin(), o.constraints.end(), g);
    return true;
  }

  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    const Derivatives& d = derivatives(toVector(x));
    if (!d.ok) return false;
    std::copy(d.grad_f.begin(), d.grad_f.end(), grad_f);
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {  // structure only: dense, row-major
      Ipopt::Index e = 0;
      for (std::size_t k = 0; k < m_; ++k)
        for (std::size_t i = 0; i < n_; ++i, ++e) {
          iRow[e] = static_cast<Ipopt::Index>(k);
          jCol[e] = static_cast<Ipopt::Index>(i);
        }
      return true;
    }
    const Derivatives& d = derivatives(toVector(x));
    if (!d.ok) return false;
    std::copy(d.jac_g.begin(), d.jac_g.end(), values);
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    const double wall = secondsSince(t0_);
    history.push_back({iter, obj_value, inf_pr, wall});
    iteration_ = iter + 1;  // evaluations from now on serve the next iteration
    if (options_.on_iteration) options_.on_iteration(iter, obj_value);
    if (wall > options_.max_wall_s) {
      wall_limit_hit = true;
      return false;  // Ipopt stops with User_Requested_Stop
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_final = toVector(x);
    finalized = true;
  }

 private:
  struct Derivatives {
    bool ok = false;
    std::vector<double> grad_f;  // n
    std::vector<double> jac_g;   // m x n, row-major
  };

  std::vector<double> toVector(const Ipopt::Number* x) const {
    return std::vector<double>(x, x + n_);
  }

  // Ipopt keeps its iterates inside the bounds (bound_relax_factor = 0); the clamp guarantees
  // the black box is never asked for a point outside its box even if that ever changed.
  std::vector<double> inBox(std::vector<double> x) const {
    for (std::size_t i = 0; i < n_; ++i)
      x[i] = std::clamp(x[i], parameters_[i].lower, parameters_[i].upper);
    return x;
  }

  void record(const std::vector<double>& x, const PointOutcome& o, const char* purpose) {
    evaluations.push_back({x, o.objective, o.constraints, purpose, iteration_});
    if (!o.ok && first_error.empty()) {
      first_error = o.error;
      first_error_x = x;
    }
  }

  // The central-difference gradient and Jacobian at x: the 2n stencil points (and the centre,
  // if not evaluated yet) in one parallel batch.
  const Derivatives& derivatives(const std::vector<double>& x) {
    auto it = derivatives_.find(x);
    if (it != derivatives_.end()) return it->second;

    const std::vector<double> centre = inBox(x);
    const bool need_centre = points_.find(x) == points_.end();
    std::vector<std::vector<double>> batch;
    std::vector<Stencil> stencils(n_);
    if (need_centre) batch.push_back(centre);
    for (std::size_t i = 0; i < n_; ++i) {
      stencils[i] =
          centralDifferenceStencil(parameters_[i], centre[i], options_.function_relative_error);
      if (stencils[i].plus >
          stencils[i].minus) {  // a fixed parameter (lower == upper) has no stencil
        std::vector<double> xm = centre, xp = centre;
        xm[i] = stencils[i].minus;
        xp[i] = stencils[i].plus;
        batch.push_back(std::move(xm));
        batch.push_back(std::move(xp));
      }
    }
    std::vector<PointOutcome> results = evaluator_.run(batch);

    std::size_t b = 0;
    if (need_centre) {
      record(batch[0], results[0], "point");
      points_.emplace(x, std::move(results[0]));
      b = 1;
    }
    Derivatives d;
    d.ok = true;
    d.grad_f.assign(n_, 0.0);
    d.jac_g.assign(m_ * n_, 0.0);
    for (std::size_t i = 0; i < n_; ++i) {
      if (!(stencils[i].plus > stencils[i].minus)) continue;
      const PointOutcome& lo = results[b];
      const PointOutcome& hi = results[b + 1];
      record(batch[b], lo, "gradient");
      record(batch[b + 1], hi, "gradient");
      b += 2;
      if (!lo.ok || !hi.ok) {
        d.ok = false;
        continue;
      }
      const double width = stencils[i].plus - stencils[i].minus;
      d.grad_f[i] = (hi.objective - lo.objective) / width;
      for (std::size_t k = 0; k < m_; ++k)
        d.jac_g[k * n_ + i] = (hi.constraints[k] - lo.constraints[k]) / width;
    }
    return derivatives_.emplace(x, std::move(d)).first->second;
  }

  const std::vector<Parameter>& parameters_;
  const std::vector<ConstraintSpec>& constraints_;
  const TunerOptions& options_;
  Clock::time_point t0_;
  std::size_t n_, m_;
  Evaluator evaluator_;
  int iteration_ = 0;
  std::map<std::vector<double>, PointOutcome> points_;
  std::map<std::vector<double>, Derivatives> derivatives_;
};

// ---------------------------------------------------------------------------------------------
const char* statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

// The end of "Ipopt stopped after N iterations…" for the statuses that need nothing but the
// status to explain.
std::string whyIpoptStopped(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solved_To_Acceptable_Level:
      return " at a point that meets only its looser 'acceptable' tolerances.";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return " because its search direction became too small, often a sign that the "
             "finite-difference gradients are dominated by evaluation noise.";
    case Ipopt::Diverging_Iterates: return " because the iterates diverged.";
    case Ipopt::Restoration_Failed:
      return " because its feasibility restoration failed to reduce the constraint violation.";
    case Ipopt::Invalid_Number_Detected:
      return " because an evaluation failed or returned a non-finite value.";
    default: return std::string(" with status ") + statusName(s) + '.';
  }
}

std::string describe(Ipopt::ApplicationReturnStatus s, const TuningResult& r,
                     const TunerOptions& o) {
  std::ostringstream m;
  m.precision(3);
  const std::string after = " after " + std::to_string(r.iterations) + " iterations";
  switch (s) {
    case Ipopt::Solve_Succeeded:
      m << "Ipopt converged to a local optimum within the tolerances" << after << '.';
      break;
    case Ipopt::Infeasible_Problem_Detected:
      m << "Ipopt found no feasible point: it converged to a point of local infeasibility" << after
        << ", so the constraints seem unsatisfiable together within the parameter bounds.";
      break;
    case Ipopt::User_Requested_Stop:
      m << "Stopped" << after << " because the wall-time limit of " << o.max_wall_s
        << " s was reached.";
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
      m << "Stopped at the iteration limit (max_iterations = " << o.max_iterations
        << ") before converging.";
      break;
    default: m << "Ipopt stopped" << after << whyIpoptStopped(s); break;
  }
  return m.str();
}

double maxViolation(const std::vector<double>& c, const std::vector<ConstraintSpec>& specs) {
  double v = 0;
  for (std::size_t k = 0; k < c.size(); ++k) v = std::max(v, c[k] - specs[k].upper);
  return v;
}

void validate(const BlackBoxProblem& problem, const std::vector<Parameter>& parameters,
              const std::vector<ConstraintSpec>& constraints, const TunerOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("tune: " + what); };
  if (parameters.empty()) bad("there are no parameters to tune");
  for (const Parameter& p : parameters) {
    const std::string id = "parameter '" + p.name + "'";
    if (!std::isfinite(p.lower) || !std::isfinite(p.upper) || !std::isfinite(p.start))
      bad(id + " has a non-finite bound or start value");
    if (p.lower > p.upper)
      bad(id + " has lower bound " + std::to_string(p.lower) + " > upper bound " +
          std::to_string(p.upper));
    if (p.start < p.lower || p.start > p.upper)
      bad(id + " starts at " + std::to_string(p.start) + ", outside its bounds [" +
          std::to_string(p.lower) + ", " + std::to_string(p.upper) + "]");
    if (!(p.scale > 0) || !std::isfinite(p.scale)) bad(id + " needs a finite, positive scale");
  }
  for (const ConstraintSpec& c : constraints)
    if (!std::isfinite(c.upper)) bad("constraint '" + c.name + "' has a non-finite upper bound");
  if (problem.caseCount() == 0) bad("the problem has no cases");
  if (o.max_iterations < 0) bad("max_iterations must be >= 0");
  if (!(o.max_wall_s >= 0)) bad("max_wall_s must be >= 0");
  if (!(o.function_relative_error > 0 && o.function_relative_error < 1))
    bad("function_relative_error must be in (0, 1)");
  if (!(o.tolerance > 0) || !(o.constraint_tolerance > 0))
    bad("tolerance and constraint_tolerance must be > 0");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Step choice. The central difference (f(x+h) - f(x-h)) / 2h has truncation error h^2 |f'''| / 6
// and, since each f carries a relative error eps_f (the integrator's tolerance, not just machine
// rounding), an evaluation error of about eps_f |f| / h. With f and f''' of the same typical size
// over a scale s (|f'''| ~ |f| / s^3) the sum h^2/(6 s^3) + eps_f/h is minimal at
// h = cbrt(3 eps_f) * s, giving an error ~ eps_f^(2/3) rather than the eps_f^(1/2) of a forward
// difference. s = max(|x|, scale) keeps the step relative for large values and finite near 0.
double centralDifferenceStep(const Parameter& p, double x, double function_relative_error) {
  double h = std::cbrt(3 * function_relative_error) * std::max(std::abs(x), p.scale);
  return std::min(h, 0.5 * (p.upper - p.lower));  // a box narrower than 2h: shrink h to fit
}

Stencil centralDifferenceStencil(const Parameter& p, double x, double function_relative_error) {
  const double h = centralDifferenceStep(p, x, function_relative_error);
  // Shift the whole stencil (keeping its width 2h) rather than switching to a one-sided formula:
  // a black box need not be defined outside its box, and the equal width keeps the noise error
  // the same. Since 2h <= upper - lower, the shifted stencil fits.
  double centre = std::clamp(x, p.lower + h, p.upper - h);
  Stencil s{centre - h, centre + h};
  if (s.minus < p.lower) s.minus = p.lower;  // guard against rounding
  if (s.plus > p.upper) s.plus = p.upper;
  return s;
}

TuningResult tune(const BlackBoxProblem& problem, const std::vector<Parameter>& parameters,
                  const std::vector<ConstraintSpec>& constraints, const TunerOptions& options) {
  validate(problem, parameters, constraints, options);
  const Clock::time_point t0 = Clock::now();
  unsigned threads = options.threads != 0 ? options.threads : std::thread::hardware_concurrency();
  if (threads == 0) threads = 1;

  // Owned by Ipopt's SmartPtr; `nlp` stays valid while `owner` lives.
  auto* nlp = new TunerNlp(problem, parameters, constraints, options, threads, t0);
  Ipopt::SmartPtr<Ipopt::TNLP> owner = nlp;

  TuningResult r;
  for (const Parameter& p : parameters) r.x_start.push_back(p.start);
  {
    const PointOutcome& start = nlp->point(r.x_start);
    if (start.ok) {
      r.objective_start = start.objective;
      r.constraints_start = start.constraints;
    } else {
      r.objective_start = kNaN;
      // A wrong constraint count is the caller's bug, not a numerical failure: say so now.
      if (start.error.rfind("constraints() returned", 0) == 0)
        throw std::invalid_argument("tune: " + start.error);
    }
  }

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& opt = *app->Options();
  opt.SetStringValue("sb", "yes");  // no banner
  opt.SetIntegerValue("print_level", options.print_level);
  opt.SetStringValue("hessian_approximation", "limited-memory");
  opt.SetIntegerValue("max_iter", options.max_iterations);
  opt.SetNumericValue("tol", options.tolerance);
  opt.SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  opt.SetStringValue("nlp_scaling_method",
                     options.scale_to_bounds ? "user-scaling" : "gradient-based");
  if (options.acceptable_tolerance > 0.0) {
    opt.SetNumericValue("acceptable_tol", options.acceptable_tolerance);
    opt.SetIntegerValue("acceptable_iter", options.acceptable_iterations);
  }
  opt.SetStringValue("honor_original_bounds", "yes");
  // Ipopt by default relaxes the bounds by 1e-8 relative; then iterates (and the stencil around
  // them) could leave the box, where a black box may not be defined.
  opt.SetNumericValue("bound_relax_factor", 0.0);

  Ipopt::ApplicationReturnStatus status = app->Initialize("");  // "": no ipopt.opt from the cwd
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(owner);

  r.status = statusName(status);
  r.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::IsValid(app->Statistics()))
    r.iterations = app->Statistics()->IterationCount();
  else if (!nlp->history.empty())
    r.iterations = nlp->history.back().iteration;

  r.x_final = nlp->finalized ? nlp->x_final : r.x_start;
  {
    const PointOutcome& fin = nlp->point(r.x_final);
    r.objective_final = fin.ok ? fin.objective : kNaN;
    r.constraints_final = fin.constraints;
  }

  // x_best among the points Ipopt asked for (the stencil points are not candidates: they were
  // only ever meant for derivatives). Ties keep the earliest, so the choice is deterministic.
  const EvaluationRecord* best = nullptr;
  bool best_feasible = false;
  double best_violation = 0;
  for (const EvaluationRecord& e : nlp->evaluations) {
    if (e.purpose != "point" || e.constraints.size() != constraints.size() ||
        !std::isfinite(e.objective))
      continue;
    const double v = maxViolation(e.constraints, constraints);
    const bool feasible = v <= options.constraint_tolerance;
    const bool better = best == nullptr || (feasible && !best_feasible) ||
                        (feasible && best_feasible && e.objective < best->objective) ||
                        (!feasible && !best_feasible && v < best_violation);
    if (better) {
      best = &e;
      best_feasible = feasible;
      best_violation = v;
    }
  }
  if (best != nullptr) {
    r.x_best = best->x;
    r.objective_best = best->objective;
    r.constraints_best = best->constraints;
  } else {
    r.x_best = r.x_start;
    r.objective_best = kNaN;
  }

  // One sentence: the status, then (on failure) the first evaluation error and how far from
  // feasible the best point is.
  r.message = describe(status, r, options);
  if (!r.success) {
    std::ostringstream m;
    m.precision(3);
    if (!nlp->first_error.empty())
      m << "; the first failed evaluation reported: " << nlp->first_error;
    if (best != nullptr && !best_feasible)
      m << "; the least infeasible point found violates a constraint by " << best_violation;
    if (!m.str().empty()) r.message = r.message.substr(0, r.message.size() - 1) + m.str() + '.';
  }

  r.case_evaluations = nlp->caseEvaluations();
  r.evaluations = std::move(nlp->evaluations);
  r.history = std::move(nlp->history);
  r.wall_s = secondsSince(t0);
  return r;
}

}  // namespace ecpd::tuning
