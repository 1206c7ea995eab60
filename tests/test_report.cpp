// report.html is built from the files of a verification only: `ecpd report DIR` rebuilds the
// bytes `ecpd verify` wrote, the page is well-formed, and what it shows is verification.json's.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "common/errors.h"
#include "reports/atomic_file.h"
#include "reports/browser.h"
#include "reports/html.h"
#include "reports/numeric_csv.h"
#include "reports/plots.h"
#include "reports/simulation_output.h"
#include "reports/verification_output.h"
#include "reports/verification_report.h"
#include "tests/browser_check.h"
#include "tests/cli_fixture.h"
#include "verification/campaign.h"

namespace ecpd::reports {
namespace {

namespace fs = std::filesystem;

using testing::slurp;

void spit(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

int ecpdReport(const fs::path& dir, const std::string& flags = "") {
  const std::string cmd =
      fmt::format("{} report {} {} >/dev/null 2>&1", ECPD_BINARY, dir.string(), flags);
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

// Two short scenarios (a sampled adaptive subject with its own integrator, a PD baseline with
// per-joint gains), each with one push.
const std::string kCampaign =
    "name: report-probe\nscenarios:\n" +
    testing::shortPushEntry("adaptive", "0.3",
                            "    integrator: {method: cvode-adams, rtol: 1.0e-7, atol: 1.0e-9}\n") +
    R"(  - name: pd-baseline
    role: baseline
    controller: {type: pd, rate_hz: 500, kp0: [10, 11, 12, 13, 14, 15, 16], kd0: 4}
    initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
    disturbances:
      - {type: force, link: arm_right_4_link, direction: {tangent_of: arm_right_2_joint}, magnitude: 8, start: 0.05, end: 0.15}
    duration: 0.3
)";

// Tag balance of an HTML page with inline SVG: every element opened is closed, in order,
// except the void elements and self-closed ones. Returns "" or what is wrong.
std::string unbalancedTags(const std::string& html) {
  static const std::set<std::string> kVoid{"meta", "br", "hr", "img", "input", "link", "wbr"};
  std::vector<std::string> open;
  for (std::size_t at = html.find('<'); at != std::string::npos; at = html.find('<', at + 1)) {
    if (html.compare(at, 4, "<!--") == 0) {
      at = html.find("-->", at);
      if (at == std::string::npos) return "unclosed comment";
      continue;
    }
    if (html.compare(at, 9, "<![CDATA[") == 0) {
      at = html.find("]]>", at);
      if (at == std::string::npos) return "unclosed CDATA";
      continue;
    }
    const std::size_t end = html.find('>', at);
    if (end == std::string::npos) return fmt::format("unclosed tag at {}", at);
    const std::string tag = html.substr(at + 1, end - at - 1);
    if (tag.empty()) return fmt::format("empty tag at {}", at);
    if (tag[0] == '!' || tag[0] == '?') continue;  // doctype, XML prolog
    const bool closing = tag[0] == '/';
    const std::size_t name_end = tag.find_first_of(" \t\n/", closing ? 1 : 0);
    const std::string name =
        tag.substr(closing ? 1 : 0, name_end == std::string::npos ? std::string::npos
                                                                  : name_end - (closing ? 1 : 0));
    if (closing) {
      if (open.empty() || open.back() != name)
        return fmt::format("</{}> at {} closes <{}>", name, at,
                           open.empty() ? "nothing" : open.back());
      open.pop_back();
    } else if (tag.back() != '/' && !kVoid.count(name)) {
      open.push_back(name);
      if (name == "style" || name == "script") {  // raw text up to its end tag
        const std::size_t close = html.find("</" + name, end);
        if (close == std::string::npos) return "unclosed <" + name + ">";
        at = close - 1;
      }
    }
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

class ReportFromFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("ecpd_report_test_" + std::to_string(::getpid()));
    fs::create_directories(root_);
    spit(root_ / "campaign.yaml", kCampaign);
    campaign_ =
        new verification::Campaign(verification::loadCampaign((root_ / "campaign.yaml").string()));
    outcome_ = new verification::CampaignOutcome(verification::runCampaign(*campaign_));
    dir_ = root_ / "out";
    writeVerification(dir_.string(), *campaign_, *outcome_);
    html_ = slurp(dir_ / "report.html");
    json_ = nlohmann::json::parse(slurp(dir_ / "verification.json"));
  }
  static void TearDownTestSuite() {
    delete outcome_;
    delete campaign_;
    fs::remove_all(root_);
  }
  // A copy of the verification's folder to edit.
  static fs::path copyOfOutput(const std::string& name) {
    const fs::path copy = root_ / name;
    fs::remove_all(copy);
    fs::copy(dir_, copy, fs::copy_options::recursive);
    return copy;
  }

  static fs::path root_, dir_;
  static verification::Campaign* campaign_;
  static verification::CampaignOutcome* outcome_;
  static std::string html_;
  static nlohmann::json json_;
};
fs::path ReportFromFiles::root_, ReportFromFiles::dir_;
verification::Campaign* ReportFromFiles::campaign_ = nullptr;
verification::CampaignOutcome* ReportFromFiles::outcome_ = nullptr;
std::string ReportFromFiles::html_;
nlohmann::json ReportFromFiles::json_;

TEST_F(ReportFromFiles, EcpdReportRebuildsTheSameBytes) {
  const fs::path dir = copyOfOutput("rebuild");
  fs::remove(dir / "report.html");
  ASSERT_EQ(ecpdReport(dir), 0);
  EXPECT_TRUE(slurp(dir / "report.html") == html_)
      << "ecpd report differs from what ecpd verify wrote";
  // Negative twin: one number of one trace changed (T, drawn in the energies panel), and the
  // rebuilt report differs.
  const fs::path trace = dir / "adaptive" / "trace.csv";
  std::string text = slurp(trace);
  const std::string header = text.substr(0, text.find('\n'));
  const auto column =
      std::count(header.begin(), header.begin() + header.find(",T,") + 1, ',');  // T's index
  std::size_t at =
      text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;  // the third data row
  for (int k = 0; k < column; ++k) at = text.find(',', at) + 1;
  text.replace(at, text.find(',', at) - at, "0.987654321");
  spit(trace, text);
  ASSERT_EQ(ecpdReport(dir), 0);
  EXPECT_FALSE(slurp(dir / "report.html") == html_);
}

TEST_F(ReportFromFiles, IsWellFormedWithSixSvgPanelsPerScenario) {
  EXPECT_EQ(unbalancedTags(html_), "");
  EXPECT_NE(unbalancedTags(html_ + "<div>"), "");  // the checker can fail
  EXPECT_NE(unbalancedTags("<p><b>x</p></b>"), "");
  std::size_t svgs = 0;
  for (std::size_t at = html_.find("<svg"); at != std::string::npos;
       at = html_.find("<svg", at + 1))
    ++svgs;
  EXPECT_EQ(svgs, 6u * outcome_->scenarios.size());
  for (const auto& s :
       json_["scenarios"]) {  // each scenario's heading, and its six panels after it
    const std::size_t at = html_.find(fmt::format("<h2 id=\"{}\">", s["name"].get<std::string>()));
    ASSERT_NE(at, std::string::npos) << s["name"];
    const std::string joint = s["figure_joint"];
    for (const std::string& title : std::vector<std::string>{
             "Energies", "Gains of " + joint, "Position of " + joint, "Torque of " + joint,
             "Power budget of V, integrated", "Lyapunov function V (eq. 4.7)"})
      EXPECT_NE(html_.find(title, at), std::string::npos) << title;
  }
}

TEST_F(ReportFromFiles, TheVerdictTableIsVerificationJsons) {
  const std::size_t matched = testing_support::verdictRowsMatching(html_, json_);
  EXPECT_EQ(matched, json_["properties"].size());
  EXPECT_GT(matched, 0u);
}

TEST_F(ReportFromFiles, VerificationJsonCarriesWhatTheFiguresNeedAndTheProvenance) {
  ASSERT_EQ(json_["scenarios"].size(), 2u);
  const auto& a = json_["scenarios"][0];
  const auto& pd = json_["scenarios"][1];
  EXPECT_EQ(a["integrator"],
            nlohmann::json({{"method", "cvode-adams"}, {"rtol", 1e-7}, {"atol", 1e-9}}));
  EXPECT_EQ(pd["integrator"]["method"], "arkode-erk");  // the default for a sampled law
  EXPECT_EQ(pd["integrator"]["rtol"], 1e-8);
  EXPECT_EQ(a["disturbance_intervals_s"], nlohmann::json::parse("[[0.1, 0.2]]"));
  EXPECT_EQ(pd["disturbance_intervals_s"], nlohmann::json::parse("[[0.05, 0.15]]"));
  EXPECT_EQ(a["controller"]["type"], "adaptive");
  EXPECT_EQ(a["controller"]["rate_hz"], 1000.0);
  EXPECT_EQ(a["controller"]["stability"], "ros");
  EXPECT_EQ(a["controller"]["energy_feedback"], "previous");
  EXPECT_EQ(a["controller"]["torque_limits"], "urdf");
  for (const char* key : {"energy_limit", "alpha", "beta", "eta", "gain_rise_rate"})
    EXPECT_TRUE(a["controller"][key].is_number()) << key;
  EXPECT_EQ(pd["controller"]["type"], "pd");
  EXPECT_EQ(pd["controller"]["rate_hz"], 500.0);
  EXPECT_EQ(pd["controller"]["kp0"], nlohmann::json::parse("[10, 11, 12, 13, 14, 15, 16]"));
  EXPECT_EQ(pd["controller"]["kd0"].size(), 7u);
  const auto& joints = outcome_->scenarios[0].run.joints;
  EXPECT_NE(std::find(joints.begin(), joints.end(), a["figure_joint"].get<std::string>()),
            joints.end());
  EXPECT_TRUE(json_["findings"].is_array());
  EXPECT_TRUE(json_["claims"].is_array());
  // The provenance table of the report shows the integrator and its tolerances.
  EXPECT_NE(html_.find("<tr><td>adaptive</td><td>cvode-adams</td><td>1e-07</td><td>1e-09</"
                       "td><td>1000</td><td>adaptive</td>"),
            std::string::npos);
  EXPECT_NE(html_.find("<tr><td>pd-baseline</td><td>arkode-erk</td><td>1e-08</td><td>1e-10</"
                       "td><td>500</td><td>pd</td><td>10, 11, 12, 13, 14, 15, 16</td><td>4</td>"),
            std::string::npos);
}

TEST_F(ReportFromFiles, TheFilesHoldTheNumbersOfTheRunInMemory) {
  const auto& run = outcome_->scenarios[0].run;
  const NumericCsv trace = readNumericCsv((dir_ / "adaptive" / "trace.csv").string());
  const NumericCsv budget = readNumericCsv((dir_ / "adaptive" / "budget.csv").string());
  ASSERT_EQ(trace.rows(), run.trace.size());
  ASSERT_EQ(budget.rows(), run.trace.size());
  const std::string j = json_["scenarios"][0]["figure_joint"];
  const int k =
      static_cast<int>(std::find(run.joints.begin(), run.joints.end(), j) - run.joints.begin());
  auto close = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
  };
  std::size_t bad = 0;
  for (std::size_t i = 0; i < run.trace.size(); ++i) {
    const auto& r = run.trace[i];
    bad += !close(trace.column("T")[i], r.T) + !close(trace.column("L")[i], r.L) +
           !close(trace.column("V")[i], r.V) + !close(trace.column("kp_" + j)[i], r.kp[k]) +
           !close(trace.column("tau_" + j)[i], r.tau[k]) +
           !close(budget.column("tau_cmd_" + j)[i], r.tau_cmd[k]) +
           !close(budget.column("dV_gain")[i], r.dV_gain) +
           !close(budget.column("external")[i], r.budget[simulation::kExternal]);
  }
  EXPECT_EQ(bad, 0u);
}

nlohmann::json withFindingAndClaim(nlohmann::json v) {
  v["findings"] = nlohmann::json::array({{{"id", "lctrl_departure_after_reference_step"},
                                          {"scenario", "adaptive"},
                                          {"title", "L_ctrl <departs> from L"},
                                          {"value", 0.125},
                                          {"unit", "J"},
                                          {"text", "after the step, \"L_ctrl\" & L differ"}}});
  v["claims"] = nlohmann::json::array({{{"claim", "peak energy <stays> under L_lim"},
                                        {"scenario", "pd-baseline"},
                                        {"quantity", "peak_energy_J"},
                                        {"condition", "< 0.8"},
                                        {"thesis", nullptr},
                                        {"ecpd", 0.93},
                                        {"holds", false},
                                        {"why", "the baseline's gains & the push"}}});
  return v;
}

TEST_F(ReportFromFiles, FindingsAndClaimsAreRenderedEscapedAfterTheVerdictTable) {
  const std::string html = verdictHtml(withFindingAndClaim(json_), "");
  const std::size_t findings = html.find("<h2>What the law does here (computed findings)</h2>");
  const std::size_t claims = html.find("<h2>The thesis's claims beside ecpd's</h2>");
  ASSERT_NE(findings, std::string::npos);
  ASSERT_NE(claims, std::string::npos);
  EXPECT_LT(html.find("</table>"), findings);  // after the verdict table
  EXPECT_LT(findings, claims);
  EXPECT_LT(claims, html.find("<h2>Provenance</h2>"));
  EXPECT_NE(html.find("L_ctrl &lt;departs&gt; from L"), std::string::npos);
  EXPECT_NE(html.find("after the step, &quot;L_ctrl&quot; &amp; L differ"), std::string::npos);
  EXPECT_NE(html.find("<td>0.125 J</td>"), std::string::npos);
  EXPECT_NE(
      html.find(
          "<td>peak energy &lt;stays&gt; under L_lim</td><td>pd-baseline</td><td>peak_energy_J</td>"
          "<td>&lt; 0.8</td><td>—</td><td>0.93</td><td>does not hold here</td>"
          "<td>the baseline&#39;s gains &amp; the push</td>"),
      std::string::npos)
      << html;
  EXPECT_EQ(html.find("<departs>"), std::string::npos);
  EXPECT_EQ(html.find("<stays>"), std::string::npos);
  EXPECT_EQ(unbalancedTags(html), "");
  // Negative twin: with the arrays empty neither section is there.
  nlohmann::json empty = json_;
  empty["findings"] = nlohmann::json::array();
  empty["claims"] = nlohmann::json::array();
  const std::string bare = verdictHtml(empty, "");
  EXPECT_EQ(bare.find("computed findings"), std::string::npos);
  EXPECT_EQ(bare.find("claims beside"), std::string::npos);
}

TEST_F(ReportFromFiles, AMissingOrMistypedFieldIsNamed) {
  auto why = [](const nlohmann::json& v) {
    try {
      verdictHtml(v, "", "DIR/verification.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(why(json_), "");
  nlohmann::json v = json_;
  v.erase("campaign");
  EXPECT_EQ(why(v), "DIR/verification.json: campaign: missing, expected a string");
  v = withFindingAndClaim(json_);
  v["claims"][0]["holds"] = "yes";
  EXPECT_EQ(why(v), "DIR/verification.json: claims[0].holds: is string, expected true or false");
  v = json_;
  v["scenarios"][1]["integrator"].erase("rtol");
  EXPECT_EQ(why(v),
            "DIR/verification.json: scenarios[1].integrator.rtol: missing, expected a number");
}

// A verification.json in which the first property of the subject scenario fails as recorded
// (an accepted deviation, with a reason that holds markup) and the second fails unrecorded.
nlohmann::json withDeviations(nlohmann::json v) {
  for (auto& p : v["properties"])
    if (p["scenario"] == "adaptive" && p["id"] == "energy_bound") {
      p["status"] = "fail";
      p["expected"] = "fail";
      p["why"] = "the <push> is too strong & recorded";
    } else if (p["scenario"] == "adaptive" && p["id"] == "convergence") {
      p["status"] = "fail";
    }
  v["verdict"] = "fail";
  v["requirements_verdict"] = "violated";
  return v;
}

TEST_F(ReportFromFiles, TheFirstScreenAnswersTheReviewerInOrder) {
  EXPECT_EQ(
      json_["requirements_verdict"],
      outcome_->requirements == verification::RequirementsVerdict::Held ? "held" : "violated");
  const std::string html = verdictHtml(withDeviations(json_), "");
  const std::vector<std::string> order{
      "Requirements: <b>violated</b>",
      "<h2>Requirements per subject scenario</h2>",
      "<h2>Accepted deviations</h2>",
      "<h2>Regression verdict: <span class=\"fail\">fail</span></h2>",
      "<h2>Scenario × property</h2>",
      "<h2>Evidence: every property of every scenario</h2>",
      "<h2>Provenance</h2>"};
  std::size_t last = 0;
  for (const auto& marker : order) {
    const std::size_t at = html.find(marker);
    ASSERT_NE(at, std::string::npos) << marker;
    EXPECT_GT(at, last) << marker;
    last = at;
  }
  // The accepted deviation with its reason, escaped; the unrecorded failure listed as such.
  EXPECT_NE(html.find("<tr class=\"accepted\"><td>adaptive</td><td>energy_bound</td>"),
            std::string::npos);
  EXPECT_NE(html.find("the &lt;push&gt; is too strong &amp; recorded"), std::string::npos);
  EXPECT_EQ(html.find("<push>"), std::string::npos);
  EXPECT_NE(html.find("<li>adaptive <code>convergence</code> is fail where pass is recorded</li>"),
            std::string::npos);
  // Only subject scenarios have a requirements row; the energy cell compares peak L with L_lim.
  const std::size_t table = html.find("<table class=\"requirements\">"),
                    end = html.find("</table>", table);
  const std::string requirements = html.substr(table, end - table);
  EXPECT_NE(requirements.find("<tr><td>adaptive</td>"), std::string::npos);
  EXPECT_EQ(requirements.find("pd-baseline"), std::string::npos);
  const auto& energy = json_["properties"][0];
  ASSERT_EQ(energy["id"], "energy_bound");
  const double peak = energy["value"].get<double>(), limit = energy["limit"].get<double>();
  EXPECT_NE(requirements.find(
                fmt::format("{:.4g} J {} {:.4g} J", peak, peak <= limit ? "≤" : "&gt;", limit)),
            std::string::npos)
      << requirements;
  EXPECT_NE(requirements.find(fmt::format("<td class=\"num\">{:+.4f}</td>", limit - peak)),
            std::string::npos);  // the margin
  EXPECT_NE(requirements.find("(recorded: accepted deviation)"), std::string::npos);
  // The matrix colours each cell by its outcome.
  EXPECT_NE(html.find("<td class=\"accepted\">fail*</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"fail\">fail</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"baseline\">"), std::string::npos);
  EXPECT_EQ(unbalancedTags(html), "");
  // Negative twin: the run as it is has no recorded failure and says so.
  EXPECT_NE(html_.find("<p>None: no property of a subject scenario is recorded as failing.</p>"),
            std::string::npos);
  EXPECT_EQ(html.find("<p>None: no property"), std::string::npos);
}

TEST_F(ReportFromFiles, LinksTheFullResolutionFilesOfEachScenario) {
  for (const char* file : {"trace.csv", "budget.csv", "summary.json"}) {
    EXPECT_NE(html_.find(fmt::format("<a href=\"adaptive/{}\">", file)), std::string::npos) << file;
    EXPECT_TRUE(fs::exists(dir_ / "adaptive" / file));
  }
  EXPECT_EQ(urlSegment("a b/../c?#"), "a%20b%2F..%2Fc%3F%23");
  EXPECT_EQ(urlSegment(".."), "%2E%2E");
  EXPECT_EQ(urlSegment("sim-pd_15N.v2"), "sim-pd_15N.v2");
}

TEST_F(ReportFromFiles, EveryPanelHasABoxInChromiumThatScalesWithThePage) {
  std::string error;
  const std::vector<testing_support::Box> wide =
      testing_support::renderedPanelBoxes(dir_ / "report.html", &error, 1400);
  ASSERT_EQ(wide.size(), 6u * outcome_->scenarios.size()) << error;
  EXPECT_EQ(testing_support::emptyBoxes(wide), 0u);
  // One panel a row on a narrow page: the panel follows the page's width, keeping its aspect.
  const std::vector<testing_support::Box> narrow =
      testing_support::renderedPanelBoxes(dir_ / "report.html", &error, 700);
  const std::vector<testing_support::Box> medium =
      testing_support::renderedPanelBoxes(dir_ / "report.html", &error, 850);
  ASSERT_EQ(narrow.size(), wide.size()) << error;
  ASSERT_EQ(medium.size(), wide.size()) << error;
  EXPECT_EQ(testing_support::emptyBoxes(narrow), 0u);
  EXPECT_GT(medium[0].width - narrow[0].width, 100.0);  // 150 px more page, as much more panel
  EXPECT_NEAR(narrow[0].height / narrow[0].width, 300.0 / 640.0, 0.02);
  EXPECT_NEAR(wide[0].height / wide[0].width, 300.0 / 640.0, 0.02);
  EXPECT_TRUE(testing_support::screenshot(
      dir_ / "report.html", testing_support::artefactDir() / "verification-report.png"));
  // Negative twin: main's layout (a viewBox-only SVG in a flex item that shrinks to its
  // content) renders at 0 × 0, and the check says so.
  const fs::path old = root_ / "old-layout.html";
  spit(old,
       "<!DOCTYPE html><html><head><style>.panels{display:flex;flex-wrap:wrap} "
       ".panel{margin:4px}</style></head>"
       "<body><div class=\"panels\"><div class=\"panel\"><svg viewBox=\"0 0 640 300\"><rect "
       "width=\"640\" "
       "height=\"300\" fill=\"red\"/></svg></div></div></body></html>");
  const std::vector<testing_support::Box> broken = testing_support::renderedPanelBoxes(old, &error);
  ASSERT_EQ(broken.size(), 1u) << error;
  EXPECT_EQ(testing_support::emptyBoxes(broken), 1u)
      << broken[0].width << " x " << broken[0].height;
}

TEST_F(ReportFromFiles, PdfFirstPageCarriesTheVerdicts) {
  const fs::path dir = copyOfOutput("pdf");
  ASSERT_EQ(ecpdReport(dir, "--pdf"), 0);
  ASSERT_TRUE(fs::exists(dir / "report.pdf"));
  EXPECT_EQ(slurp(dir / "report.html"), html_);  // the page is the same with or without --pdf
  const double ink = testing_support::inkOnFirstPage(
      dir / "report.pdf", testing_support::artefactDir() / "verification-report-page1.png");
  EXPECT_GT(ink, 0.005);
  const std::string text = testing_support::textOfFirstPage(dir / "report.pdf");
  EXPECT_NE(text.find("Requirements:"), std::string::npos) << text;
  EXPECT_NE(text.find("Regression verdict"), std::string::npos) << text;
  EXPECT_EQ(text.find("Evidence: every property"),
            std::string::npos);  // the evidence starts a later page
  // Negative twin: a blank page's PDF has no ink.
  spit(dir / "blank.html", "<!DOCTYPE html><html><body></body></html>");
  printToPdf((dir / "blank.html").string(), (dir / "blank.pdf").string());
  EXPECT_LT(testing_support::inkOnFirstPage(dir / "blank.pdf"), 1e-4);
}

TEST_F(ReportFromFiles, VerifyShowsProgressOnStderrOnlyAndQuietSilencesIt) {
  auto verify = [&](const std::string& flags, std::string& out, std::string& err) {
    const std::string cmd =
        fmt::format("{} verify {} --out {} {} >{} 2>{}", ECPD_BINARY,
                    (root_ / "campaign.yaml").string(), (root_ / "progress").string(), flags,
                    (root_ / "stdout").string(), (root_ / "stderr").string());
    const int status = std::system(cmd.c_str());
    out = slurp(root_ / "stdout");
    err = slurp(root_ / "stderr");
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  };
  std::string out, err;
  ASSERT_EQ(verify("", out, err), 0) << err;
  // Not a terminal: one line per finished scenario, the last one 2/2.
  EXPECT_NE(err.find("[verify report-probe] 2/2 "), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 2) << err;
  EXPECT_EQ(out.find("[verify"), std::string::npos) << out;
  EXPECT_NE(out.find("report-probe: requirements "), std::string::npos) << out;
  ASSERT_EQ(verify("--quiet", out, err), 0);
  EXPECT_EQ(err, "");
}

// Every file of an output folder by its path inside it, with what changes from run to run
// taken out: the "wall_s" and "date" lines of the JSON files and the date on report.html.
std::map<std::string, std::string> filesOutsideTimes(const fs::path& dir) {
  static const std::regex kDate("run [0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z");
  std::map<std::string, std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string text = slurp(entry.path());
    if (entry.path().extension() == ".json") {
      std::istringstream lines(text);
      text.clear();
      for (std::string line; std::getline(lines, line);)
        if (line.find("\"wall_s\"") == std::string::npos &&
            line.find("\"date\"") == std::string::npos)
          text += line + "\n";
    }
    if (entry.path().filename() == "report.html")
      text = std::regex_replace(text, kDate, "run DATE");
    out[fs::relative(entry.path(), dir).string()] = text;
  }
  return out;
}

// The first file that differs between two output folders ("" when none does), by name.
std::string firstDifference(const fs::path& a, const fs::path& b) {
  const auto fa = filesOutsideTimes(a), fb = filesOutsideTimes(b);
  for (const auto& [name, text] : fa) {
    const auto other = fb.find(name);
    if (other == fb.end()) return name + " (only in " + a.string() + ")";
    if (other->second != text) return name;
  }
  for (const auto& [name, text] : fb)
    if (!fa.count(name)) return name + " (only in " + b.string() + ")";
  return "";
}

// `ecpd verify` writes each scenario's folder inside the campaign's pool as its runs end: the
// output is writeVerification's (every folder written after the whole campaign), byte for
// byte outside wall times and the date, whether the pool has one thread or two.
TEST_F(ReportFromFiles, FoldersWrittenInThePoolAreTheSameBytesForOneOrTwoThreads) {
  for (unsigned threads : {1u, 2u}) {
    SCOPED_TRACE(threads);
    const fs::path dir = root_ / fmt::format("pool{}", threads);
    fs::remove_all(dir);
    fs::create_directories(dir);
    const verification::CampaignOutcome o =
        runAndWriteVerification(dir.string(), *campaign_, threads);
    ASSERT_EQ(o.scenarios.size(), campaign_->scenarios.size());
    EXPECT_TRUE(fs::exists(dir / "adaptive" / "trace.csv"));
    EXPECT_EQ(firstDifference(dir_, dir), "");
  }
  // Negative twin: the same campaign with one push 1 N stronger writes other files, and the
  // comparison says which.
  const fs::path twin = root_ / "pool-twin";
  fs::remove_all(twin);
  fs::create_directories(twin);
  std::string text = kCampaign;
  text.replace(text.find("magnitude: 8"), 12, "magnitude: 9");
  spit(root_ / "twin.yaml", text);
  runAndWriteVerification(twin.string(), verification::loadCampaign((root_ / "twin.yaml").string()),
                          2);
  const std::string differs = firstDifference(dir_, twin);
  EXPECT_NE(differs, "");
  EXPECT_EQ(differs.find("only in"), std::string::npos) << differs;
}

// The report is the same whatever the number of threads reading the files and of gnuplot
// processes drawing the panels (the panels are shared among them in contiguous runs).
TEST_F(ReportFromFiles, TheSameReportForAnyNumberOfThreads) {
  const std::string one = reportFromDirectory(dir_.string(), 1);
  EXPECT_TRUE(one == html_);
  for (unsigned threads : {2u, 3u, 7u})
    EXPECT_TRUE(reportFromDirectory(dir_.string(), threads) == one) << threads;
  // Negative twin: one number of the baseline's trace changed (its V, drawn last) changes the
  // report built on several threads.
  const fs::path dir = copyOfOutput("threads");
  const fs::path trace = dir / "pd-baseline" / "trace.csv";
  std::string text = slurp(trace);
  const std::string header = text.substr(0, text.find('\n'));
  const auto column = std::count(header.begin(), header.begin() + header.find(",V,") + 1, ',');
  std::size_t at = text.find('\n', text.find('\n') + 1) + 1;  // the second data row
  for (int k = 0; k < column; ++k) at = text.find(',', at) + 1;
  text.replace(at, text.find(',', at) - at, "0.987654321");
  spit(trace, text);
  EXPECT_FALSE(reportFromDirectory(dir.string(), 3) == one);
}

// A scenario's folder that cannot be written inside the pool (a file is in its way) fails the
// run with the message naming it, and the output folder keeps its old content whole, with no
// staging folder left beside it; the twin without the file in the way replaces it.
TEST_F(ReportFromFiles, AFolderFailingInThePoolLeavesTheOldOutputWhole) {
  const fs::path out = root_ / "replaced";
  fs::remove_all(out);
  auto staged = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(root_))
      n += e.path().filename().string().rfind(".replaced.ecpd-", 0) == 0;
    return n;
  };
  {  // the twin: nothing in the way, the output goes in place
    OutputFolder folder(out.string());
    runAndWriteVerification(folder.staging(), *campaign_, 2);
    folder.commit();
  }
  ASSERT_TRUE(fs::exists(out / "verification.json"));
  const auto old = filesOutsideTimes(out);
  const std::string old_json = slurp(out / "verification.json");
  std::string message;
  {
    OutputFolder folder(out.string());
    std::ofstream(fs::path(folder.staging()) / "pd-baseline") << "in the way\n";
    try {
      runAndWriteVerification(folder.staging(), *campaign_, 2);
      folder.commit();
    } catch (const InputError& e) {
      message = e.what();
    }
    EXPECT_EQ(staged(), 1u);  // the staging folder, until the OutputFolder goes
  }
  EXPECT_NE(message.find("pd-baseline: cannot create the folder"), std::string::npos) << message;
  EXPECT_EQ(slurp(out / "verification.json"), old_json) << "the old output must stay whole";
  EXPECT_TRUE(filesOutsideTimes(out) == old);
  EXPECT_EQ(staged(), 0u);
}

// Panels drawn by several gnuplot processes are the SVG each gives drawn alone.
TEST(PlotSvgs, EachPanelIsTheSameWhateverTheNumberOfProcesses) {
  std::vector<Panel> panels;
  for (int p = 0; p < 5; ++p) {
    Panel panel{fmt::format("panel {}", p), "t (s)", "J", {}, {{"y", {}}, {"z", {}}}, {}};
    if (p == 2) panel.shaded.push_back({0.2, 0.4});
    for (int i = 0; i <= 200; ++i) {
      panel.x.push_back(i * 0.005);
      panel.series[0].y.push_back(std::sin(i * 0.05 * (p + 1)));
      panel.series[1].y.push_back(0.01 * i * p);
    }
    panels.push_back(panel);
  }
  std::vector<std::string> alone;
  for (const Panel& panel : panels) alone.push_back(plotSvg(panel));
  for (unsigned processes : {1u, 2u, 3u, 9u})
    EXPECT_TRUE(plotSvgs(panels, processes) == alone) << processes;
  // Negative twin: the panels in another order are not the SVGs in the first order.
  std::vector<Panel> swapped = panels;
  std::swap(swapped[0], swapped[4]);
  EXPECT_FALSE(plotSvgs(swapped, 2) == alone);
}

// The CSVs' numbers are printf's %.10g (10 significant digits, correctly rounded), and a NaN
// "nan": each field of a row of chosen values, against snprintf.
TEST(TraceCsv, NumbersAreWrittenAsPrintfsTenSignificantDigits) {
  const std::vector<double> values{0.0,
                                   -0.0,
                                   1e-5,
                                   0.1,
                                   1.0 / 3.0,
                                   2.0 / 3.0e-7,
                                   123456789012.0,
                                   9999999999.5,
                                   5e-324,
                                   2.2250738585072014e-308,
                                   1.7976931348623157e308,
                                   -12345.678901234,
                                   INFINITY,
                                   -INFINITY,
                                   0.5e-10,
                                   1e10};
  simulation::RunResult run;
  for (std::size_t j = 0; j < values.size(); ++j) run.joints.push_back(fmt::format("j{}", j));
  simulation::TraceRow row;
  row.q =
      Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  row.qd = row.q_ref = row.tau = row.kp = row.kd = Eigen::VectorXd::Zero(row.q.size());
  run.trace.push_back(row);
  const std::string csv = traceCsv(run);
  const std::string data = csv.substr(csv.find('\n') + 1);
  std::vector<std::string> fields;
  std::istringstream in(data.substr(0, data.find('\n')));
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  ASSERT_GT(fields.size(), values.size());
  auto printfs = [](double x, const char* format) {
    char text[64];
    std::snprintf(text, sizeof text, format, x);
    return std::string(text);
  };
  for (std::size_t j = 0; j < values.size(); ++j)
    EXPECT_EQ(fields[1 + j], printfs(values[j], "%.10g")) << j;  // field 0 is t
  // Negative twin: the same numbers at 17 digits are other text for 1/3.
  EXPECT_NE(fields[5], printfs(values[4], "%.17g"));
}

// M4 per pixel column: the first, lowest, highest and last sample of each column are drawn.
TEST(DrawnSamples, KeepEveryColumnsExtremesAndFarFewerSamples) {
  const std::size_t n = 12001;
  std::vector<double> x(n), y(n);
  std::uint64_t state = 42;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 1e-3 * static_cast<double>(i);
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    y[i] =
        std::sin(x[i]) + 0.01 * static_cast<double>(state >> 40) / static_cast<double>(1ULL << 24);
  }
  y[7777] = 3.0;   // a one-sample spike
  y[2222] = -2.0;  // and a dip
  const int columns = 384;
  // Every column's first, lowest, highest and last sample, by the definition.
  auto missing = [&](const std::vector<std::size_t>& drawn) {
    std::set<std::size_t> kept(drawn.begin(), drawn.end());
    std::size_t absent = 0;
    for (std::size_t i = 0; i < n;) {
      const long c =
          static_cast<long>(std::min<double>(columns - 1, std::floor(x[i] / x.back() * columns)));
      std::size_t first = i, lo = i, hi = i, last = i;
      for (; i < n && static_cast<long>(std::min<double>(
                          columns - 1, std::floor(x[i] / x.back() * columns))) == c;
           ++i) {
        if (y[i] < y[lo]) lo = i;
        if (y[i] > y[hi]) hi = i;
        last = i;
      }
      absent += !kept.count(first) + !kept.count(lo) + !kept.count(hi) + !kept.count(last);
    }
    return absent;
  };
  const std::vector<std::size_t> m4 = drawnSamples(x, y, columns, 225, -2.5, 3.5, 0.0);
  EXPECT_EQ(missing(m4), 0u);
  EXPECT_LE(m4.size(), 4u * columns);
  // Negative twin: every tenth sample (main's stride) misses extremes, the spike among them.
  std::vector<std::size_t> stride;
  for (std::size_t i = 0; i < n; i += 10) stride.push_back(i);
  EXPECT_GT(missing(stride), 0u);
  EXPECT_FALSE(std::binary_search(stride.begin(), stride.end(), 7777u));
  // Thinned (0.25 px): fewer samples still, the spike, the dip and the ends kept.
  const std::vector<std::size_t> thin = drawnSamples(x, y, columns, 225, -2.5, 3.5);
  EXPECT_LT(thin.size(), m4.size());
  for (std::size_t i : {std::size_t{0}, std::size_t{2222}, std::size_t{7777}, n - 1})
    EXPECT_TRUE(std::binary_search(thin.begin(), thin.end(), i)) << i;
  // A straight line is two samples; a non-finite sample is kept and breaks the line.
  std::vector<double> line(n);
  for (std::size_t i = 0; i < n; ++i) line[i] = 2.0 * x[i];
  EXPECT_EQ(drawnSamples(x, line, columns, 225, 0, 24).size(), 2u);
  line[5000] = NAN;
  const std::vector<std::size_t> broken = drawnSamples(x, line, columns, 225, 0, 24);
  EXPECT_TRUE(std::binary_search(broken.begin(), broken.end(), 5000u));
  EXPECT_EQ(broken.size(), 5u);  // the ends, the NaN and the samples either side of it
}

TEST(NumericCsv, ReadsColumnsByNameAndNamesTheLineOfAMalformedRow) {
  const NumericCsv csv = parseNumericCsv("t,x,s\n0,1.5,inf\n0.001,-2e-3,nan\n", "f.csv");
  ASSERT_EQ(csv.rows(), 2u);
  EXPECT_EQ(csv.column("x"), (std::vector<double>{1.5, -2e-3}));
  EXPECT_TRUE(std::isinf(csv.column("s")[0]));
  EXPECT_TRUE(std::isnan(csv.column("s")[1]));
  auto why = [](const std::string& text, const std::string& column = "t") {
    try {
      parseNumericCsv(text, "f.csv").column(column);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(why("t,x\n0,1\n1,2\n"), "");
  EXPECT_EQ(why("t,x\n0,1\n1,2,3\n"),
            "f.csv: line 3: 3 fields, expected 2 (one per header column)");
  EXPECT_EQ(why("t,x\n0,1\n1,abc\n"), "f.csv: line 3: column 'x' is 'abc', expected a number");
  EXPECT_EQ(why("t,x\n0,1\n1,\n"), "f.csv: line 3: column 'x' is '', expected a number");
  EXPECT_EQ(why("t,x\n0,1\n\n1,2\n"),
            "f.csv: line 3: 1 fields, expected 2 (one per header column)");
  EXPECT_EQ(why("t,x\n0,1x\n"), "f.csv: line 2: column 'x' is '1x', expected a number");
  EXPECT_EQ(why("", "t"), "f.csv: line 1: no header row (expected comma-separated column names)");
  EXPECT_EQ(why("t,x\n0,1\n", "y"), "f.csv: no column 'y' in the header (expected it there)");
  EXPECT_EQ(why("t,x\n", "x"), "");  // a header and no rows is a trace of no ticks
  EXPECT_EQ(parseNumericCsv("t,x\n", "f.csv").rows(), 0u);
}

// The law's s is NaN where a = b = 0, and its sign bit can be set (0/−0): fmt writes such a NaN
// "-nan" (the negative twin), the CSVs "nan" whatever the sign, and read it back as NaN.
TEST(TraceCsv, WritesEveryNaNAsNanWhateverItsSign) {
  const double negative_nan = std::copysign(NAN, -1.0);
  ASSERT_EQ(fmt::format("{:.10g}", negative_nan), "-nan");  // what a plain format would write
  simulation::RunResult run;
  run.joints = {"j"};
  simulation::TraceRow row;
  row.q = row.qd = row.q_ref = row.tau = row.kp = row.kd = Eigen::VectorXd::Zero(1);
  row.q[0] = negative_nan;
  row.s = negative_nan;
  row.b = NAN;
  run.trace.push_back(row);
  run.trace.push_back(row);
  for (const std::string& csv : {traceCsv(run), budgetCsv(run)}) {
    EXPECT_EQ(csv.find("-nan"), std::string::npos) << csv;
  }
  const std::string trace = traceCsv(run);
  EXPECT_NE(trace.find(",nan,"), std::string::npos) << trace;
  const NumericCsv back = parseNumericCsv(trace, "trace.csv");
  EXPECT_TRUE(std::isnan(back.column("s")[1]));
  EXPECT_TRUE(std::isnan(back.column("q_j")[0]));
}

}  // namespace
}  // namespace ecpd::reports
