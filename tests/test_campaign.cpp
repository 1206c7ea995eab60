// Campaigns: the verdict follows each subject's `expect`; baselines never decide it; bad
// campaign files are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <vector>

#include "common/errors.h"
#include "verification/campaign.h"

#include <fmt/format.h>

namespace ecpd::verification {
namespace {

namespace fs = std::filesystem;

std::string writeCampaign(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("ecpd_campaign_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

const char* kScenario = R"(
    controller: {type: adaptive, rate_hz: 0, torque_limits: none}
    initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
    disturbances:
      - {type: force, link: arm_right_4_link, direction: {tangent_of: arm_right_2_joint}, magnitude: 5, start: 0.2, end: 0.5}
    duration: 4.0
    settle: {joint: arm_right_2_joint, band: 0.1, relative_to: deflection}
)";

std::string campaign(const std::string& expect, const std::string& role = "subject",
                     const std::string& extra = "") {
  return std::string("name: probe\nscenarios:\n  - name: gentle\n    role: ") + role +
         "\n    expect: " + expect + "\n" + extra + kScenario;
}

const char* kFailWhy = "{energy_bound: {status: fail, why: \"recorded\"}}";

TEST(Campaign, TheVerdictPassesWhenEverySubjectPropertyIsAsExpected) {
  const CampaignOutcome ok = runCampaign(loadCampaign(writeCampaign("ok.yaml", campaign("{}"))));
  ASSERT_EQ(ok.scenarios.size(), 1u);
  EXPECT_EQ(ok.scenarios[0].properties.size(), 10u);  // contact_energy included
  for (const auto& p : ok.scenarios[0].properties) EXPECT_TRUE(p.pass) << p.id << ": " << p.detail;
  EXPECT_EQ(ok.verdict, Verdict::Pass);
  EXPECT_EQ(ok.requirements, RequirementsVerdict::Held);
  // Negative twin: the same run against an expectation it does not meet.
  const CampaignOutcome wrong =
      runCampaign(loadCampaign(writeCampaign("wrong.yaml", campaign(kFailWhy))));
  EXPECT_EQ(wrong.verdict, Verdict::Fail);
  EXPECT_EQ(wrong.requirements,
            RequirementsVerdict::Held);  // the run itself kept every requirement
  // A baseline never decides the verdict.
  const CampaignOutcome baseline =
      runCampaign(loadCampaign(writeCampaign("base.yaml", campaign(kFailWhy, "baseline"))));
  EXPECT_EQ(baseline.verdict, Verdict::Pass);
}

TEST(Campaign, TheRequirementsVerdictIgnoresWhatIsRecordedAndBaselines) {
  // L_lim far below what the push puts in: energy_bound fails (and with the gains that low the
  // arm does not return into its band: convergence too). Recorded as failing, the
  // regression verdict passes, and the requirements verdict is still violated.
  const std::string low = "    why: \"L_lim set below the push's energy on purpose\"\n";
  auto run = [&](const std::string& name, const std::string& role) {
    std::string text = campaign("{energy_bound: fail, convergence: fail}", role, low);
    text.replace(text.find("torque_limits: none}"), 20,
                 "torque_limits: none, energy_limit: 1.0e-4, beta: 5.0e-5}");
    return runCampaign(loadCampaign(writeCampaign(name + ".yaml", text)));
  };
  const CampaignOutcome subject = run("low", "subject");
  ASSERT_FALSE(subject.scenarios[0].properties[0].pass);  // energy_bound
  for (const auto& p : subject.scenarios[0].properties)
    EXPECT_TRUE(p.pass || p.id == "energy_bound" || p.id == "convergence")
        << p.id << ": " << p.detail;
  EXPECT_EQ(subject.verdict, Verdict::Pass);
  EXPECT_EQ(subject.requirements, RequirementsVerdict::Violated);
  EXPECT_EQ(subject.scenarios[0].expected[0].why,
            "L_lim set below the push's energy on purpose");  // the top-level why
  // The same run as a baseline decides neither verdict.
  const CampaignOutcome baseline = run("low-baseline", "baseline");
  EXPECT_EQ(baseline.requirements, RequirementsVerdict::Held);
  EXPECT_EQ(toString(subject.requirements), std::string("violated"));
  EXPECT_EQ(toString(baseline.requirements), std::string("held"));
}

// What runCampaign's `done` sees, inside the pool, is each scenario's outcome complete and as
// the campaign returns it: integrator_agreement computed (not its placeholder), an expectation
// per property, the primary run's trace; once per scenario, for one thread or two.
TEST(Campaign, DoneSeesEachScenarioCompleteAsReturned) {
  std::string stronger = kScenario;
  stronger.replace(stronger.find("magnitude: 5"), 12, "magnitude: 7");
  const std::string text = std::string("name: pair\nscenarios:\n  - name: a\n    role: subject") +
                           kScenario + "  - name: b\n    role: baseline" + stronger;
  const Campaign c = loadCampaign(writeCampaign("pair.yaml", text));
  // A scenario's outcome in a form to compare: every property, the expectations, the trace.
  auto seen = [](const ScenarioOutcome& o) {
    std::string s = fmt::format("{} rows {} expected {}", o.scenario.name, o.run.trace.size(),
                                o.expected.size());
    for (const auto& p : o.properties)
      s += fmt::format("; {} {} {:.17g} {:.17g} {}", p.id, p.pass, p.value, p.limit, p.detail);
    if (!o.run.trace.empty()) s += fmt::format("; q {:.17g}", o.run.trace.back().q.sum());
    return s;
  };
  for (unsigned threads : {1u, 2u}) {
    SCOPED_TRACE(threads);
    std::mutex m;
    std::map<std::size_t, std::vector<std::string>> inside;
    const CampaignOutcome out =
        runCampaign(c, threads, {}, [&](std::size_t i, const ScenarioOutcome& o) {
          const std::lock_guard<std::mutex> lock(m);
          inside[i].push_back(seen(o));
          const auto agreement =
              std::find_if(o.properties.begin(), o.properties.end(),
                           [](const auto& p) { return p.id == "integrator_agreement"; });
          EXPECT_EQ(agreement->limit, 1e-4) << "integrator_agreement is still its placeholder";
          EXPECT_NE(agreement->detail, "");
        });
    ASSERT_EQ(out.scenarios.size(), 2u);
    ASSERT_EQ(inside.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      ASSERT_EQ(inside[i].size(), 1u) << "once per scenario";
      EXPECT_EQ(inside[i][0], seen(out.scenarios[i]));
      EXPECT_EQ(out.scenarios[i].expected.size(), out.scenarios[i].properties.size());
    }
    // Negative twin: the comparison tells the two scenarios apart.
    EXPECT_NE(inside[0][0], seen(out.scenarios[1]));
  }
}

TEST(Campaign, AsExpectedComparesTheOutcomeWithTheRecord) {
  PropertyResult p{"energy_bound", "s", true, 0.0, 1.0, ""};
  simulation::Expect pass{simulation::Expectation::Pass, ""},
      fail{simulation::Expectation::Fail, "why"};
  EXPECT_TRUE(asExpected(p, pass));
  EXPECT_FALSE(asExpected(p, fail));
  p.pass = false;
  EXPECT_TRUE(asExpected(p, fail));
  EXPECT_FALSE(asExpected(p, pass));
}

TEST(Campaign, RefusesBadFilesNamingTheField) {
  auto why = [](const std::string& text) {
    try {
      loadCampaign(writeCampaign("bad.yaml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(why("name: x\n").find("scenarios: expected a non-empty list"), std::string::npos);
  EXPECT_NE(
      why("name: x\nscenarios: [absent.yaml]\n").find("absent.yaml: cannot open the scenario file"),
      std::string::npos);
  EXPECT_NE(why("name: x\ncolour: red\nscenarios: [a.yaml]\n").find("colour: unknown key"),
            std::string::npos);
  EXPECT_NE(why(campaign("{energy_bounds: fail}")).find("expect.energy_bounds: unknown property"),
            std::string::npos);
  // Every expectation carries its reason: the long form's why, or a top-level why for the one-word form.
  EXPECT_EQ(why(campaign(kFailWhy)), "");
  EXPECT_EQ(
      why(campaign("{energy_bound: fail}", "subject", "    why: \"the push is too strong\"\n")),
      "");
  EXPECT_NE(
      why(campaign("{energy_bound: fail}"))
          .find(
              "expect.energy_bound: scenario 'gentle', property energy_bound: no reason recorded"),
      std::string::npos)
      << why(campaign("{energy_bound: fail}"));
  EXPECT_NE(why(campaign("{convergence: {status: pass}}"))
                .find("scenario 'gentle', property convergence: no reason"),
            std::string::npos);
  EXPECT_NE(why(campaign("{convergence: {status: fail, why: \"  \"}}"))
                .find("property convergence: no reason"),
            std::string::npos);
  EXPECT_NE(why(campaign("{convergence: {why: \"x\"}}")).find("expect.convergence.status: missing"),
            std::string::npos);
  EXPECT_NE(why(campaign("{convergence: {status: fail, why: x, because: y}}"))
                .find("expect.convergence.because: unknown key"),
            std::string::npos);
}

}  // namespace
}  // namespace ecpd::verification

#include <regex>

#include <nlohmann/json.hpp>

#include "reports/verification_output.h"
#include "tests/browser_check.h"

namespace ecpd::verification {
namespace {

TEST(Report, HasOnePlotPerPanelAndTheVerdictTablesNumbersAreVerificationJsons) {
  const Campaign c = loadCampaign(writeCampaign("report.yaml", campaign("{}")));
  const CampaignOutcome outcome = runCampaign(c);
  const fs::path dir = fs::temp_directory_path() / ("ecpd_report_" + std::to_string(::getpid()));
  reports::writeVerification(dir.string(), c, outcome);
  std::ifstream html_in(dir / "report.html"), json_in(dir / "verification.json");
  const std::string html((std::istreambuf_iterator<char>(html_in)),
                         std::istreambuf_iterator<char>());
  const nlohmann::json v = nlohmann::json::parse(json_in);
  // Six panels per scenario (energies, gains, position, torque, budget, V), each an SVG.
  std::size_t svgs = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1))
    ++svgs;
  EXPECT_EQ(svgs, 6u * outcome.scenarios.size());
  EXPECT_EQ(std::count(html.begin(), html.end(), '<'), std::count(html.begin(), html.end(), '>'));
  EXPECT_NE(html.find("</html>"), std::string::npos);
  // Every row of the verdict table carries the status, value and limit of verification.json.
  EXPECT_EQ(testing_support::verdictRowsMatching(html, v), v["properties"].size());
  ASSERT_EQ(v["provenance"]["inputs"].size(), 2u);  // the campaign file and the URDF
  EXPECT_EQ(v["provenance"]["inputs"][0]["sha256"].get<std::string>().size(), 64u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ecpd::verification
