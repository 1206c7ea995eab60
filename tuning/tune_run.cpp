#include "tuning/tune_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "common/parallel.h"
#include "tuning/scenario_problem.h"

namespace ecpd::tuning {
namespace {

// Runs every scenario (in parallel, results in order): the motion only, no power budget.
std::vector<simulation::RunResult> runAll(const std::vector<simulation::Scenario>& scenarios,
                                          unsigned threads) {
  std::vector<simulation::RunResult> out(scenarios.size());
  parallelFor(out.size(), threads,
              [&](std::size_t i) { out[i] = simulation::runScenario(scenarios[i], {}, false); });
  return out;
}

}  // namespace

std::size_t progressSteps(const TuningSpec& spec) {
  // The start point, Ipopt's iterations (0 to max_iterations), the re-verification's scenarios.
  return 1 + static_cast<std::size_t>(spec.max_iterations + 1) + spec.training.size() +
         spec.validation.size();
}

TuneOutcome runTuning(const TuningSpec& spec, unsigned threads,
                      const std::function<void(const std::string&)>& step) {
  const auto wall_start = std::chrono::steady_clock::now();
  TuneOutcome out;
  std::vector<bool> reachable;
  for (const auto& sc : spec.training) {
    out.feasibility.push_back(checkFeasibility(sc));
    reachable.push_back(out.feasibility.back().reachable);
  }

  // The start point, on every scenario: the "before" of the report, and the objective's
  // normalisation on the training set.
  std::vector<simulation::Scenario> all = spec.training;
  all.insert(all.end(), spec.validation.begin(), spec.validation.end());
  const std::vector<double> x0 = startOf(spec);
  std::vector<simulation::Scenario> before_scenarios;
  for (const auto& sc : all) before_scenarios.push_back(withParameters(sc, spec, x0));
  const std::vector<simulation::RunResult> before = runAll(before_scenarios, threads);
  out.simulations += before.size();
  if (step) step("the start point's runs");
  std::vector<std::vector<double>> at_start;
  for (std::size_t k = 0; k < spec.training.size(); ++k)
    at_start.push_back(measuresOf(before_scenarios[k], before[k], spec.smooth_max_sharpness));

  const ScenarioTuningProblem problem(spec, reachable, at_start);
  out.parameters = parametersOf(spec);
  out.constraints = problem.constraintSpecs();
  TunerOptions options;
  options.max_iterations = spec.max_iterations;
  options.max_wall_s = spec.max_wall_s;
  options.threads = threads;
  // The finite-difference step (black_box_tuner.h: h = cbrt(3 ε_f)·max(|x|, scale)) with
  // ε_f = rtol, the integrator's relative tolerance: h ≈ 3e-3 relative at rtol 1e-8. Measured
  // (build/bench/tuning_bench, train-30N, d(smooth peak L)/dβ at the start point): the central
  // difference is flat to 1e-5 for steps from 3e-3 to 1e-4 relative (the measures are accurate
  // to ~1e-10, better than rtol), off by 9e-5 at 1e-2 (truncation) and by 6e-4 at 1e-6 (noise).
  // On scenarios/tune-thesis.yaml, ε_f = 100·rtol (h ≈ 1.4e-2) reached the same point after 25
  // iterations (objective 0.161666 against 0.161669): the choice is not critical there.
  double rtol = 0.0;
  for (const auto& sc : spec.training) rtol = std::max(rtol, sc.tolerances.rtol);
  options.function_relative_error = std::max(rtol, 1e-12);
  options.tolerance = 1e-4;             // the objective is a sum of O(1) normalised terms
  options.acceptable_tolerance = 1e-2;  // the gradients' noise floor (see function_relative_error)
  options.acceptable_iterations = 4;
  options.constraint_tolerance = 1e-4 * spec.training.front().controller.law.energy_limit;
  if (step)
    options.on_iteration = [&](int k, double f) {
      step(fmt::format("Ipopt iteration {} (objective {:.6g})", k, f));
    };
  out.result = tune(problem, out.parameters, out.constraints, options);
  out.simulations += out.result.case_evaluations;
  out.optimizer_succeeded = out.result.success;
  out.tuned = out.optimizer_succeeded ? out.result.x_final : out.result.x_best;

  // Re-verify: every property, training and validation, with the tuned parameters.
  out.campaign.name = spec.name + " (tuned)";
  out.campaign.source = spec.source;
  for (const auto& sc : all) out.campaign.scenarios.push_back(withParameters(sc, spec, out.tuned));
  out.verification = verification::runCampaign(out.campaign, threads, [&](const std::string& name) {
    if (step) step("re-verified " + name);
  });
  out.simulations +=
      2 * out.campaign.scenarios.size();  // each run and its integrator_agreement twin
  for (std::size_t k = 0; k < all.size(); ++k) {
    ScenarioComparison c;
    c.scenario = all[k].name;
    c.set = k < spec.training.size() ? "training" : "validation";
    c.energy_limit_J = all[k].controller.law.energy_limit;
    c.scenario_before = before_scenarios[k];
    c.before = before[k];
    c.after = out.verification.scenarios[k].run;
    out.comparisons.push_back(std::move(c));
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

}  // namespace ecpd::tuning
