#include "tuning/scenario_problem.h"

#include <fmt/format.h>

#include "common/errors.h"
#include "controller/controller.h"
#include "model/urdf_chain.h"

#include <algorithm>
#include <cmath>

namespace ecpd::tuning {
namespace {

// Smooth maximum of values (log-sum-exp with sharpness κ): max + log(Σ exp(κ(v − max)))/κ.
// It lies in [max, max + log(N)/κ] and, unlike max, has a derivative that moves with every
// value near the top, which is what finite differences need.
double smoothMax(const std::vector<double>& v, double kappa) {
  if (v.empty()) return 0.0;
  const double top = *std::max_element(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += std::exp(kappa * (x - top));
  return top + std::log(sum) / kappa;
}

// softplus with width w: a smooth max(0, z), within w·log 2 of it.
double softplus(double z, double w) { return z > 30 * w ? z : w * std::log1p(std::exp(z / w)); }

int settleJoint(const simulation::Scenario& sc, const simulation::RunResult& run) {
  if (sc.settle)
    for (std::size_t i = 0; i < run.joints.size(); ++i)
      if (run.joints[i] == sc.settle->joint) return static_cast<int>(i);
  return -1;  // every joint
}

}  // namespace

std::vector<double> measuresOf(const simulation::Scenario& sc, const simulation::RunResult& run,
                               double sharpness) {
  if (!run.summary.failure.empty()) throw NumericalError(sc.name + ": " + run.summary.failure);
  const auto& tr = run.trace;
  const double limit = sc.controller.law.energy_limit;
  const double t_end = sc.lastDisturbanceEnd();
  const double t_start = sc.disturbances.empty() ? 0.0 : sc.disturbances.front().start;
  const int j = settleJoint(sc, run);
  std::vector<double> L, deflection, torque;
  L.reserve(tr.size());
  deflection.reserve(tr.size());
  torque.reserve(tr.size() * run.joints.size());
  double settle = 0.0;
  Eigen::VectorXd qe;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const auto& row = tr[k];
    L.push_back(row.L);
    controller::wrappedError(row.q, row.q_ref, sc.wraps, qe);  // verification::positionError
    const double e2 = j >= 0 ? qe[j] * qe[j] : qe.squaredNorm();
    if (row.t >= t_start && row.t <= t_end) deflection.push_back(std::sqrt(e2 + 1e-12));
    if (row.t >= t_end && k + 1 < tr.size()) settle += (row.t - t_end) * e2 * (tr[k + 1].t - row.t);
    for (int i = 0; i < row.tau.size(); ++i) torque.push_back(std::abs(row.tau[i]));
  }
  std::vector<double> m(kMeasureCount);
  m[kSmoothPeakEnergy] = smoothMax(L, sharpness / limit);
  m[kPeakEnergy] = run.summary.peak_energy_J;
  // Sharpness relative to the deflection itself: within log(N)/sharpness of it, relatively.
  const double top =
      deflection.empty() ? 0.0 : *std::max_element(deflection.begin(), deflection.end());
  m[kDeflection] = smoothMax(deflection, sharpness / std::max(top, 1e-9));
  // The settle band is relative (CONTRACT.md): to the deflection, or to |q_ref|. Measure the
  // error in the band's unit, so that a smaller deflection does not pass for a faster settle:
  // for an exponential return e^(−t/τ) the surrogate is τ²/4 whatever the deflection.
  double unit = 1.0;
  if (sc.settle && sc.settle->relative_to == simulation::SettleRelativeTo::Deflection)
    unit = m[kDeflection];
  else if (sc.settle && j >= 0 && std::abs(sc.q_ref[j]) > 0.0)
    unit = std::abs(sc.q_ref[j]);
  m[kSettleSurrogate] = settle / (unit * unit);
  m[kPeakTorque] = smoothMax(torque, 100.0);  // per N·m
  return m;
}

std::vector<Parameter> parametersOf(const TuningSpec& spec) {
  std::vector<Parameter> out;
  std::vector<std::string> joints;  // per-joint parameters are named by their joint
  for (const auto& p : spec.parameters)
    if (p.per_joint && joints.empty()) {
      joints = simulation::controllerModel(spec.training.front())->chain().jointNames();
    }
  for (const auto& p : spec.parameters) {
    for (std::size_t i = 0; i < p.start.size(); ++i) {
      Parameter q;
      q.name = p.per_joint ? fmt::format("{}[{}]", p.name,
                                         i < joints.size() ? joints[i] : std::to_string(i))
                           : p.name;
      q.lower = p.lower;
      q.upper = p.upper;
      q.start = p.start[i];
      // The FD step is relative to max(|x|, scale): the box's tenth keeps it sensible near 0.
      q.scale = std::max({std::abs(p.start[i]), (p.upper - p.lower) / 10.0, 1e-6});
      out.push_back(q);
    }
  }
  return out;
}

std::vector<double> startOf(const TuningSpec& spec) {
  std::vector<double> x;
  for (const auto& p : parametersOf(spec)) x.push_back(p.start);
  return x;
}

simulation::Scenario withParameters(const simulation::Scenario& sc, const TuningSpec& spec,
                                    const std::vector<double>& x) {
  simulation::Scenario out = sc;
  auto& c = out.controller;
  std::size_t at = 0;
  for (const auto& p : spec.parameters) {
    if (p.name == "alpha")
      c.law.alpha = x[at];
    else if (p.name == "beta")
      c.law.beta = x[at];
    else if (p.name == "eta")
      c.eta = x[at];
    else if (p.name == "gain_rise_rate")
      c.gain_rise_rate = x[at];
    else if (p.per_joint)
      c.law.kd_max = Eigen::Map<const Eigen::VectorXd>(x.data() + at,
                                                       static_cast<Eigen::Index>(p.start.size()));
    else
      c.law.kd_max = Eigen::VectorXd::Constant(c.law.kd_max.size(), x[at]);
    at += p.start.size();
  }
  return out;
}

ScenarioTuningProblem::ScenarioTuningProblem(const TuningSpec& spec, std::vector<bool> reachable,
                                             std::vector<std::vector<double>> at_start)
    : spec_(spec), reachable_(std::move(reachable)), at_start_(std::move(at_start)) {}

std::vector<double> ScenarioTuningProblem::evaluateCase(const std::vector<double>& x,
                                                        std::size_t k) const {
  const simulation::Scenario sc = withParameters(spec_.training[k], spec_, x);
  // The motion only: no power budget (the re-verification integrates it), and no located
  // crossings of the limit (the measures take the smooth peak of the rows' L).
  constexpr bool kPowerBudget = false, kLocateCrossings = false;
  return measuresOf(sc, simulation::runScenario(sc, {}, kPowerBudget, kLocateCrossings),
                    spec_.smooth_max_sharpness);
}

double ScenarioTuningProblem::objective(const std::vector<double>&,
                                        const std::vector<std::vector<double>>& m) const {
  auto normalised = [&](std::size_t k, int measure) {
    const double base = std::abs(at_start_[k][measure]);
    return m[k][measure] / (base > 0.0 ? base : 1.0);
  };
  const auto& w = spec_.weights;
  double J = 0.0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    J += (w.settle * normalised(k, kSettleSurrogate) - w.compliance * normalised(k, kDeflection) +
          w.peak_torque * normalised(k, kPeakTorque)) /
         static_cast<double>(m.size());
    // Where the limit is not a constraint (out of reach, or constraints.energy off), its excess
    // is a penalty: as small as the gains can make it.
    if (!spec_.energy_constraint || !reachable_[k]) {
      const double limit = spec_.training[k].controller.law.energy_limit;
      J += w.excess * softplus(m[k][kSmoothPeakEnergy] - limit, 0.01 * limit) / limit;
    }
  }
  return J;
}

std::vector<ConstraintSpec> ScenarioTuningProblem::constraintSpecs() const {
  std::vector<ConstraintSpec> out;
  for (std::size_t k = 0; k < spec_.training.size(); ++k) {
    const auto& sc = spec_.training[k];
    if (spec_.energy_constraint && reachable_[k])
      out.push_back({"energy:" + sc.name, sc.controller.law.energy_limit});
    if (spec_.min_compliance_rad)
      out.push_back({"compliance:" + sc.name, -*spec_.min_compliance_rad});
  }
  return out;
}

std::vector<double> ScenarioTuningProblem::constraints(
    const std::vector<double>&, const std::vector<std::vector<double>>& m) const {
  std::vector<double> out;
  for (std::size_t k = 0; k < spec_.training.size(); ++k) {
    if (spec_.energy_constraint && reachable_[k]) out.push_back(m[k][kSmoothPeakEnergy]);
    if (spec_.min_compliance_rad) out.push_back(-m[k][kDeflection]);
  }
  return out;
}

}  // namespace ecpd::tuning
