// The campaign's computed findings about the law, and the thesis's claims checked against
// ecpd's numbers: each finding on a run built to show it and on one built not to.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "verification/campaign.h"
#include "verification/findings.h"

namespace ecpd::verification {
namespace {

std::string bundled(const std::string& f) { return std::string(ECPD_SOURCE_DIR) + "/" + f; }

const Finding* find(const std::vector<Finding>& all, const std::string& id) {
  for (const auto& f : all)
    if (f.id == id) return &f;
  return nullptr;
}

ScenarioOutcome outcomeOf(const std::string& file, const std::vector<std::string>& overrides) {
  ScenarioOutcome o;
  o.scenario = simulation::loadScenario(bundled("scenarios/" + file), overrides);
  o.run = simulation::runScenario(o.scenario);
  return o;
}

// A two-tick synthetic trace for Algorithm 1: s < 0 on the second tick, with the applied K_p
// rising (as line 8 makes it) or falling (as the law asked).
ScenarioOutcome algorithm1Trace(double kp_after) {
  ScenarioOutcome o;
  o.scenario =
      simulation::loadScenario(bundled("scenarios/sim-elbow-adaptive-30N-algorithm1.yaml"));
  simulation::TraceRow a, b;
  a.t = 0.0, b.t = 0.001;
  a.q = b.q = Eigen::VectorXd::Constant(7, 0.1);
  a.q_ref = b.q_ref = Eigen::VectorXd::Zero(7);
  a.kp = Eigen::VectorXd::Constant(7, 10.0);
  b.kp = Eigen::VectorXd::Constant(7, kp_after);
  b.s = -0.5;
  o.run.trace.push_back(a), o.run.trace.push_back(b);
  return o;
}

TEST(Findings, Algorithm1WithNegativeSRaisesTheGainsTheLawLowers) {
  const auto rose = computeFindings({algorithm1Trace(10.5)});
  const Finding* f = find(rose, "algorithm1_negative_s");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(*f->value, 1.0);
  EXPECT_NE(f->text.find("rose on 1 of those ticks"), std::string::npos) << f->text;
  // Twin: the gains fell as asked; the finding counts the tick but no rise.
  const Finding* g = find(computeFindings({algorithm1Trace(9.5)}), "algorithm1_negative_s");
  ASSERT_NE(g, nullptr);
  EXPECT_NE(g->text.find("rose on 0 of those ticks"), std::string::npos) << g->text;
}

// energy_feedback: previous computes r from U with the last tick's gains; consistent solves
// for the energy the gains produce. At a reference step the first lags L, the second is L.
TEST(Findings, LctrlDepartsFromLAfterAReferenceStepOnlyWithPreviousFeedback) {
  // Without stability enforcement, which changes the gains after the energy was solved for.
  const std::vector<std::string> base{"duration=1.2", "controller.stability=none"};
  auto with = [&](const std::string& extra) {
    auto o = base;
    o.push_back(extra);
    return computeFindings({outcomeOf("sim-adaptive-reference-step.yaml", o)});
  };
  const auto previous = with("controller.energy_feedback=previous");
  const Finding* p = find(previous, "lctrl_departure_after_reference_step");
  ASSERT_NE(p, nullptr);
  EXPECT_GT(*p->value,
            0.1);  // J: the step puts ½·10·(0.4² + 0.4²) = 1.6 J into U with the old gains
  const auto consistent = with("controller.energy_feedback=consistent");
  const Finding* c = find(consistent, "lctrl_departure_after_reference_step");
  ASSERT_NE(c, nullptr);
  EXPECT_LT(*c->value, 1e-9) << c->text;
}

ScenarioOutcome recoveryTrace(double L_after_push) {
  ScenarioOutcome o;
  o.scenario = simulation::loadScenario(
      bundled("scenarios/sim-elbow-adaptive-30N.yaml"));  // push ends at 3 s, 0.8 J
  for (double t : {2.9, 3.0, 3.1, 3.2, 3.3}) {
    simulation::TraceRow r;
    r.t = t;
    r.L = t < 3.15 ? 0.5 : L_after_push;
    o.run.trace.push_back(r);
  }
  return o;
}

TEST(Findings, ReportsACrossingWhileTheGainsRecover) {
  const Finding* over = find(computeFindings({recoveryTrace(0.9)}), "energy_while_gains_recover");
  ASSERT_NE(over, nullptr);
  EXPECT_DOUBLE_EQ(*over->value, 0.9);
  EXPECT_NE(over->text.find("crosses the limit upward at t = 3.200"), std::string::npos)
      << over->text;
  // Over the limit when the push ends, then falling: said so, not "does not cross".
  ScenarioOutcome falling = recoveryTrace(0.7);
  falling.run.trace[1].L = 0.9;
  const Finding* at_end = find(computeFindings({falling}), "energy_while_gains_recover");
  ASSERT_NE(at_end, nullptr);
  EXPECT_NE(at_end->text.find("over the limit when the push ends"), std::string::npos)
      << at_end->text;
  const Finding* under = find(computeFindings({recoveryTrace(0.7)}), "energy_while_gains_recover");
  ASSERT_NE(under, nullptr);
  EXPECT_NE(under->text.find("does not cross"), std::string::npos) << under->text;
}

TEST(Claims, HoldOrNotAsTheMeasuredQuantitySays) {
  ScenarioOutcome o = recoveryTrace(0.7);
  o.run.summary.peak_energy_J = 1.2;
  o.run.summary.settle_time_s.reset();
  const std::string name = o.scenario.name;
  const std::vector<ClaimSpec> claims{
      {"crosses", name, "peak_energy_J", "above", 0.8, 0, 1.417, ""},
      {"stays under", name, "peak_energy_J", "below", 0, 0.8, {}, "why"},
      {"settles", name, "settle_time_s", "within", 0, 5, 3.31, ""},
      {"elsewhere", "no-such", "peak_energy_J", "above", 0, 0, {}, ""}};
  const auto checked = checkClaims(claims, {o});
  EXPECT_TRUE(checked[0].holds);
  EXPECT_EQ(*checked[0].ecpd, 1.2);
  EXPECT_FALSE(checked[1].holds);
  EXPECT_FALSE(checked[2].holds);  // never settled: no value, does not hold
  EXPECT_FALSE(checked[2].ecpd.has_value());
  EXPECT_FALSE(checked[3].holds);
}

std::string writeFile(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(Claims, BadClaimEntriesNameTheField) {
  const std::string head =
      "name: c\nscenarios: [" + bundled("scenarios/sim-elbow-pd-30N.yaml") + "]\nclaims:\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"  - {claim: x, scenario: sim-elbow-pd-30N, quantity: peak_energy_J}\n",
       "claims[0]: expected exactly one of"},
      {"  - {claim: x, scenario: sim-elbow-pd-30N, quantity: energy, above: 1}\n",
       "claims[0].quantity"},
      {"  - {claim: x, scenario: nowhere, quantity: peak_energy_J, above: 1}\n",
       "claims[0].scenario"},
      {"  - {claim: x, scenario: sim-elbow-pd-30N, quantity: peak_energy_J, within: [2, 1]}\n",
       "claims[0].within"},
      {"  - {claim: x, scenario: sim-elbow-pd-30N, quantity: peak_energy_J, above: 1, colour: "
       "red}\n",
       "claims[0].colour"}};
  for (const auto& [entry, expected] : cases) {
    try {
      loadCampaign(writeFile("claims.yaml", head + entry));
      ADD_FAILURE() << "accepted: " << entry;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(loadCampaign(
      writeFile("claims.yaml", head + "  - {claim: x, scenario: sim-elbow-pd-30N, quantity: "
                                      "peak_energy_J, above: 0.8, thesis: 1.417}\n")));
}

}  // namespace
}  // namespace ecpd::verification
