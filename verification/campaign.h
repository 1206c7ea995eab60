#pragma once
// A campaign (CONTRACT.md): scenarios, each a subject (decides the verdict) or a baseline
// (shown for comparison), every property computed on each, and the verdict: pass when every
// property of every subject comes out as its scenario's `expect` says (pass by default).
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "simulation/closed_loop.h"
#include "simulation/scenario.h"
#include "verification/findings.h"
#include "verification/properties.h"

namespace ecpd::verification {

struct Campaign {
  std::string source;
  std::string name;
  std::vector<simulation::Scenario> scenarios;
  // Per-property thresholds overriding the defaults of properties.h, by property id:
  // integrator_agreement's tolerance_rad (default 1e-4 rad) is the one used so far.
  std::map<std::string, std::map<std::string, double>> thresholds;
  std::vector<ClaimSpec> claims;  // the thesis's claims to check (findings.h)
};

// Scenario files are relative to the campaign file's folder; inline scenarios are allowed.
// `overrides` (--set) apply to every scenario. Throws InputError naming the file and field.
Campaign loadCampaign(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from the file's text; `path` names it and locates its scenario files.
Campaign parseCampaign(const std::string& text, const std::string& path,
                       const std::vector<std::string>& overrides = {});

// The regression verdict: every property of every subject as its `expect` records.
enum class Verdict { Pass, Fail };
// The requirements verdict: energy_bound, stability_condition and contact_energy (where
// computed) pass on every subject scenario, whatever `expect` says.
enum class RequirementsVerdict { Held, Violated };
const char* toString(Verdict verdict);              // "pass" | "fail"
const char* toString(RequirementsVerdict verdict);  // "held" | "violated"

// The property ids the requirements verdict is made of.
bool isRequirement(const std::string& property_id);

// Whether a property came out as its expectation records: the one test both the verdict and
// the command line's list of surprises use.
bool asExpected(const PropertyResult& property, const simulation::Expect& expected);

struct ScenarioOutcome {
  simulation::Scenario scenario;
  simulation::RunResult run;
  std::vector<PropertyResult> properties;
  std::vector<simulation::Expect>
      expected;  // per property (pass with no reason where `expect` is silent)
};

struct CampaignOutcome {
  Verdict verdict = Verdict::Pass;
  RequirementsVerdict requirements = RequirementsVerdict::Held;
  std::vector<ScenarioOutcome> scenarios;
  bool numerical_failure = false;  // some integrator gave up (exit 3)
  std::vector<Finding> findings;   // computed observations on the law (findings.h)
  std::vector<ClaimCheck> claims;  // the campaign's claims, checked
};

// Runs every scenario and computes every property (ids in CONTRACT.md), with a second,
// independent integration for integrator_agreement (rk4 at the control rate for sampled
// control, arkode-erk for the continuous-time law or cvode-adams if the run itself is
// arkode-erk, arkode-erk when the run itself is rk4; without the power budget, which only the
// primary run's properties use). The runs go in parallel on `threads` threads (0 = one per
// core), the scenarios with the longest expected runs first, each scenario's two runs one
// after the other; the outcome is
// the same whatever the number. `finished`, when given, is called once per scenario as it ends (from
// the thread that ran it, possibly several at once) with the scenario's name: progress.
// `done`, when given, is called just before `finished`, inside the pool, with the scenario's
// index in the campaign and its outcome, complete (both runs, every property, `expected`) and
// as the returned CampaignOutcome will hold it: the output of a scenario can be written while
// the other runs go on. When it throws, the campaign throws the first such failure in the
// campaign's order once the pool is done (after any run's own failure), as for a run.
using ScenarioDone = std::function<void(std::size_t index, const ScenarioOutcome& outcome)>;
CampaignOutcome runCampaign(const Campaign& campaign, unsigned threads = 0,
                            const std::function<void(const std::string&)>& finished = {},
                            const ScenarioDone& done = {});

}  // namespace ecpd::verification
