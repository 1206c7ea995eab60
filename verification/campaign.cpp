#include "verification/campaign.h"
#include "common/parallel.h"
#include "common/yaml_reader.h"
#include "simulation/scenario_list.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/errors.h"
#include "model/robot_model.h"
#include "model/urdf_chain.h"

namespace ecpd::verification {
namespace {

constexpr const char* kAgreementId = "integrator_agreement";

// The second, independent integration for integrator_agreement: rk4 at the control rate for
// sampled control, arkode-erk for the continuous-time law (cvode-adams when the run itself is
// arkode-erk: measured on sim-adaptive-30N's continuous-time law, closed_loop_bench
// ContinuousLaw, arkode-erk takes 0.44× cvode-adams's CPU, whose fixed-point iteration the
// wrist's stiff mode slows), arkode-erk when the run itself is rk4. It integrates the motion
// without the power budget: only q is compared, and the budget's quadratures would only ride
// along (on the continuous-time law they cost two more evaluations of the law per right-hand
// side).
simulation::Scenario secondRunOf(const simulation::Scenario& sc) {
  simulation::Scenario second = sc;
  if (sc.method == integrators::Method::Rk4)
    second.method = integrators::Method::ArkodeErk;
  else if (sc.controller.rate_hz > 0.0)
    second.method = integrators::Method::Rk4;
  else if (sc.method == integrators::Method::ArkodeErk)
    second.method = integrators::Method::CvodeAdams;
  else
    second.method = integrators::Method::ArkodeErk;
  return second;
}
constexpr bool kSecondRunBudget = false;

PropertyResult integratorAgreement(const simulation::Scenario& sc, const simulation::RunResult& run,
                                   const simulation::Scenario& second,
                                   const simulation::RunResult& other, double tolerance) {
  double worst = 0.0, at = 0.0;
  const std::size_t rows = std::min(run.trace.size(), other.trace.size());
  for (std::size_t i = 0; i < rows; ++i) {
    const double d = (run.trace[i].q - other.trace[i].q).cwiseAbs().maxCoeff();
    if (d > worst) {
      worst = d;
      at = run.trace[i].t;
    }
  }
  PropertyResult p{kAgreementId, sc.name, false, worst, tolerance, ""};
  p.pass = other.summary.failure.empty() && rows == run.trace.size() && worst <= tolerance;
  p.detail = fmt::format(
      "{} against {}: largest joint difference {:.3g} rad at t = {:.3f} s{}",
      integrators::toString(second.method), integrators::toString(sc.method), worst, at,
      other.summary.failure.empty() ? "" : "; the second run failed: " + other.summary.failure);
  return p;
}

// A run's expected CPU cost, relative: the pool takes the scenarios whose runs cost most first
// so that its threads end together (only the order of the jobs depends on it, never a result). Per
// simulated second, measured on the bundled campaign (thread CPU time, 2 cores): about 0.05 s
// for an error-controlled method on the 1 kHz loop, 0.03 s on the continuous-time law, 0.02 s
// for rk4 at the control rate, and 3–5 times more with the URDF's smoothed Coulomb friction,
// whose stiff mode sets the step (ARCHITECTURE.md, Performance).
double expectedCost(const simulation::Scenario& sc) {
  double per_second = sc.controller.rate_hz > 0.0 ? 0.05 : 0.03;
  if (sc.method == integrators::Method::Rk4)
    per_second = 0.02;
  else if (sc.joint_friction)
    per_second *= 4.0;
  return sc.duration * per_second;
}

}  // namespace

namespace {

// `thresholds`: per property, the named thresholds it takes (only integrator_agreement's
// tolerance_rad so far), each a finite number > 0.
std::map<std::string, std::map<std::string, double>> parseThresholds(const YAML::Node& t,
                                                                     const Reader& r) {
  static const std::map<std::string, std::set<std::string>> known{
      {kAgreementId, {"tolerance_rad"}}};
  std::map<std::string, std::map<std::string, double>> out;
  r.onlyKeys(t, "thresholds", {kAgreementId});
  for (const auto& prop : t) {
    const std::string id = prop.first.Scalar();
    const std::string field = "thresholds." + id;
    r.onlyKeys(prop.second, field, known.at(id));
    for (const auto& kv : prop.second) {
      const double v = r.number(kv.second, field + "." + kv.first.Scalar());
      if (!(v > 0.0))
        r.fail(field + "." + kv.first.Scalar(), fmt::format("{}, expected a number > 0", v));
      out[id][kv.first.Scalar()] = v;
    }
  }
  return out;
}

// `claims`: the thesis's claims the report checks (findings.h has the entry's shape).
std::vector<ClaimSpec> parseClaims(const YAML::Node& list, const Campaign& c,
                                   const std::string& path) {
  if (!list.IsSequence())
    throw InputError(fmt::format("{}: claims: expected a list of claims", path));
  std::vector<ClaimSpec> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string where = fmt::format("{}: claims[{}]", path, i);
    if (!n.IsMap())
      throw InputError(
          where +
          ": expected a mapping {claim, scenario, quantity, above|below|within, thesis, why}");
    ClaimSpec k;
    int conditions = 0;
    const Reader r(path);
    const std::string field_of = fmt::format("claims[{}]", i);
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const std::string field = field_of + "." + key;
      if (key == "claim")
        k.claim = r.text(kv.second, field);
      else if (key == "scenario")
        k.scenario = r.text(kv.second, field);
      else if (key == "quantity")
        k.quantity = r.text(kv.second, field);
      else if (key == "why")
        k.why = r.text(kv.second, field);
      else if (key == "thesis")
        k.thesis = r.number(kv.second, field);
      else if (key == "above")
        k.op = key, k.lo = r.number(kv.second, field), ++conditions;
      else if (key == "below")
        k.op = key, k.hi = r.number(kv.second, field), ++conditions;
      else if (key == "within") {
        if (!kv.second.IsSequence() || kv.second.size() != 2) r.fail(field, "expected [low, high]");
        k.op = key, k.lo = r.number(kv.second[0], field + "[0]"),
        k.hi = r.number(kv.second[1], field + "[1]"), ++conditions;
        if (k.lo > k.hi) r.fail(field, "expected low <= high");
      } else {
        r.fail(field,
               "unknown key (expected one of: claim, scenario, quantity, above, below, within, "
               "thesis, why)");
      }
    }
    if (k.claim.empty()) throw InputError(where + ".claim: missing (the claim, in words)");
    if (conditions != 1) throw InputError(where + ": expected exactly one of above, below, within");
    const auto& q = claimQuantities();
    if (std::find(q.begin(), q.end(), k.quantity) == q.end())
      throw InputError(fmt::format("{}.quantity: '{}' is not one of: {}", where, k.quantity,
                                   fmt::join(q, ", ")));
    const bool known =
        std::any_of(c.scenarios.begin(), c.scenarios.end(),
                    [&](const simulation::Scenario& sc) { return sc.name == k.scenario; });
    if (!known)
      throw InputError(
          fmt::format("{}.scenario: '{}' is not a scenario of this campaign", where, k.scenario));
    out.push_back(k);
  }
  return out;
}

}  // namespace

Campaign loadCampaign(const std::string& path, const std::vector<std::string>& overrides) {
  return parseCampaign(readInputFile(path, "campaign file", kMaxYamlBytes), path, overrides);
}

Campaign parseCampaign(const std::string& text, const std::string& path,
                       const std::vector<std::string>& overrides) {
  const YAML::Node root = loadYaml(text, path);
  const Reader r(path);
  r.onlyKeys(root, "", {"name", "scenarios", "thresholds", "claims"});
  Campaign c;
  c.source = path;
  c.name =
      root["name"] ? r.text(root["name"], "name") : std::filesystem::path(path).stem().string();
  c.scenarios = simulation::scenarioList(root["scenarios"], path, "scenarios", overrides);
  if (const YAML::Node t = root["thresholds"]) c.thresholds = parseThresholds(t, r);
  if (const YAML::Node claims = root["claims"]) c.claims = parseClaims(claims, c, path);
  return c;
}

namespace {

// The primary run and every property but integrator_agreement, which needs the second run
// too: its place in the list holds only its id until runCampaign fills it.
ScenarioOutcome runOne(const simulation::Scenario& sc) {
  ScenarioOutcome o;
  o.scenario = sc;
  o.run = simulation::runScenario(sc);
  const std::shared_ptr<const model::RobotModel> model = simulation::controllerModel(sc);
  model::RobotWorkspace robot(*model);
  const StructuralChecks structural = structuralChecks(sc, o.run, robot);
  o.properties = {energyBound(sc, o.run),
                  lyapunovIdentity(sc, o.run),
                  stabilityCondition(sc, o.run),
                  structural.skew_symmetry,
                  structural.coriolis_consistency,
                  structural.mass_matrix_pd,
                  gainPositivity(sc, o.run),
                  convergence(sc, o.run),
                  PropertyResult{kAgreementId, sc.name, false, 0.0, 0.0, ""},
                  contactEnergy(sc, o.run)};
  return o;
}

}  // namespace

const char* toString(Verdict verdict) { return verdict == Verdict::Pass ? "pass" : "fail"; }
const char* toString(RequirementsVerdict verdict) {
  return verdict == RequirementsVerdict::Held ? "held" : "violated";
}

bool isRequirement(const std::string& id) {
  return id == "energy_bound" || id == "stability_condition" || id == "contact_energy";
}

bool asExpected(const PropertyResult& property, const simulation::Expect& expected) {
  return property.pass == (expected.status == simulation::Expectation::Pass);
}

CampaignOutcome runCampaign(const Campaign& campaign, unsigned threads,
                            const std::function<void(const std::string&)>& finished,
                            const ScenarioDone& done) {
  double agreement = 1e-4;
  if (auto it = campaign.thresholds.find(kAgreementId); it != campaign.thresholds.end())
    if (auto v = it->second.find("tolerance_rad"); v != it->second.end()) agreement = v->second;
  // Scenarios are independent (each builds its own model, controller and integrator), and so
  // are a scenario's two runs: 2n jobs on a small pool, in the order below. Every result
  // lands in its own slot, so the outcome does not depend on the scheduling.
  const std::size_t n = campaign.scenarios.size();
  std::vector<ScenarioOutcome> outcomes(n);
  std::vector<simulation::Scenario> seconds;
  for (const auto& sc : campaign.scenarios) seconds.push_back(secondRunOf(sc));
  std::vector<simulation::RunResult> second_runs(n);
  // Job j < n: scenario j's primary; j ≥ n: its second run. The scenarios go in the order of
  // their two runs' expected cost, the longest first, each scenario's two jobs one after the
  // other: the threads end together, and each scenario is complete (and its folder written by
  // `done`) soon after its own runs rather than all at the end behind the cheap second runs.
  std::vector<std::size_t> by_cost(n);
  for (std::size_t i = 0; i < n; ++i) by_cost[i] = i;
  const auto cost = [&](std::size_t i) {
    return expectedCost(campaign.scenarios[i]) + expectedCost(seconds[i]);
  };
  std::stable_sort(by_cost.begin(), by_cost.end(),
                   [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
  std::vector<std::size_t> order;
  for (std::size_t i : by_cost) order.insert(order.end(), {i, n + i});
  std::vector<std::atomic<int>> jobs_left(n);
  for (auto& left : jobs_left) left = 2;
  // errors[j]: job j's (j < 2n); errors[2n + i]: `done`'s for scenario i.
  std::vector<std::exception_ptr> errors(3 * n);
  // Scenario i's outcome made whole from its two runs' slots: integrator_agreement and the
  // expectations. Only the thread that ended the later of the scenario's two jobs does it.
  auto complete = [&](std::size_t i) {
    ScenarioOutcome& o = outcomes[i];
    *std::find_if(o.properties.begin(), o.properties.end(), [](const PropertyResult& p) {
      return p.id == kAgreementId;
    }) = integratorAgreement(o.scenario, o.run, seconds[i], second_runs[i], agreement);
    second_runs[i] = {};  // only its agreement is kept
    for (const auto& p : o.properties) {
      const auto e = o.scenario.expect.find(p.id);
      o.expected.push_back(e == o.scenario.expect.end() ? simulation::Expect{} : e->second);
    }
  };
  parallelFor(order.size(), threads, [&](std::size_t k) {
    const std::size_t j = order[k], i = j % n;
    try {
      if (j < n)
        outcomes[i] = runOne(campaign.scenarios[i]);
      else
        second_runs[i] = simulation::runScenario(seconds[i], {}, kSecondRunBudget);
    } catch (...) {
      errors[j] = std::current_exception();
    }
    if (--jobs_left[i] != 0) return;  // the scenario's other run is still going
    if (!errors[i] && !errors[n + i]) {
      complete(i);
      try {
        if (done) done(i, outcomes[i]);
      } catch (...) {
        errors[2 * n + i] = std::current_exception();
      }
    }
    if (finished) finished(campaign.scenarios[i].name);
  });
  // The first failure in the campaign's order (the primary runs', then the second runs', then
  // `done`'s), whatever order the jobs ran in.
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);

  CampaignOutcome out;
  for (auto& o : outcomes) {
    if (!o.run.summary.failure.empty()) out.numerical_failure = true;
    if (o.scenario.role != simulation::Role::Subject) continue;
    for (std::size_t i = 0; i < o.properties.size(); ++i) {
      if (!asExpected(o.properties[i], o.expected[i])) out.verdict = Verdict::Fail;
      if (isRequirement(o.properties[i].id) && !o.properties[i].pass)
        out.requirements = RequirementsVerdict::Violated;
    }
  }
  for (auto& o : outcomes) out.scenarios.push_back(std::move(o));
  out.findings = computeFindings(out.scenarios);
  out.claims = checkClaims(campaign.claims, out.scenarios);
  return out;
}

}  // namespace ecpd::verification
