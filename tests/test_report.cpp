// report.html is built from the files of a verification only: `ecpd report DIR` rebuilds the
// bytes `ecpd verify` wrote, the page is well-formed, and what it shows is verification.json's.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "common/errors.h"
#include "reports/numeric_csv.h"
#include "reports/verification_output.h"
#include "reports/verification_report.h"
#include "verification/campaign.h"

namespace ecpd::reports {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

int ecpdReport(const fs::path& dir) {
  const std::string cmd = fmt::format("{} report {} >/dev/null 2>&1", ECPD_BINARY, dir.string());
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

// Two short scenarios (a sampled adaptive subject with its own integrator, a PD baseline with
// per-joint gains), each with one push.
const char* kCampaign = R"(name: report-probe
scenarios:
  - name: adaptive
    controller: {type: adaptive, rate_hz: 1000}
    initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
    disturbances:
      - {type: force, link: arm_right_4_link, direction: {tangent_of: arm_right_2_joint}, magnitude: 8, start: 0.1, end: 0.2}
    duration: 0.3
    integrator: {method: cvode-adams, rtol: 1.0e-7, atol: 1.0e-9}
  - name: pd-baseline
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
  static const std::set<std::string> kVoid{"meta", "br", "hr", "img", "input", "link"};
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
    const std::string name = tag.substr(closing ? 1 : 0, name_end == std::string::npos ? std::string::npos
                                                                                      : name_end - (closing ? 1 : 0));
    if (closing) {
      if (open.empty() || open.back() != name)
        return fmt::format("</{}> at {} closes <{}>", name, at, open.empty() ? "nothing" : open.back());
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
    campaign_ = new verification::Campaign(verification::loadCampaign((root_ / "campaign.yaml").string()));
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
  EXPECT_TRUE(slurp(dir / "report.html") == html_) << "ecpd report differs from what ecpd verify wrote";
  // Negative twin: one number of one trace changed (T, drawn in the energies panel), and the
  // rebuilt report differs.
  const fs::path trace = dir / "adaptive" / "trace.csv";
  std::string text = slurp(trace);
  const std::string header = text.substr(0, text.find('\n'));
  const auto column = std::count(header.begin(), header.begin() + header.find(",T,") + 1, ',');  // T's index
  std::size_t at = text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;  // the third data row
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
  for (std::size_t at = html_.find("<svg"); at != std::string::npos; at = html_.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, 6u * outcome_->scenarios.size());
  for (const auto& s : json_["scenarios"]) {  // each scenario's heading, and its six panels after it
    const std::size_t at = html_.find(fmt::format("<h2 id=\"{}\">", s["name"].get<std::string>()));
    ASSERT_NE(at, std::string::npos) << s["name"];
    const std::string joint = s["figure_joint"];
    for (const std::string& title : std::vector<std::string>{"Energies", "Gains of " + joint, "Position of " + joint, "Torque of " + joint,
                                    "Power budget of V, integrated", "Lyapunov function V (eq. 4.7)"})
      EXPECT_NE(html_.find(title, at), std::string::npos) << title;
  }
}

TEST_F(ReportFromFiles, TheVerdictTableIsVerificationJsons) {
  const std::regex row("<tr class=\"[a-z]+\"><td>([^<]*)</td><td>[^<]*</td><td>([^<]*)</td><td>([^<]*)</td><td>([^<]*)</td><td>([^<]*)</td><td>([^<]*)</td>");
  std::size_t matched = 0;
  for (auto it = std::sregex_iterator(html_.begin(), html_.end(), row); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    for (const auto& p : json_["properties"])
      if (p["scenario"] == m[1].str() && p["id"] == m[2].str()) {
        EXPECT_EQ(p["status"], m[3].str());
        EXPECT_EQ(p["expected"], m[4].str());
        EXPECT_EQ(fmt::format("{:.6g}", p["value"].get<double>()), m[5].str()) << p["id"];
        EXPECT_EQ(fmt::format("{:.6g}", p["limit"].get<double>()), m[6].str()) << p["id"];
        ++matched;
      }
  }
  EXPECT_EQ(matched, json_["properties"].size());
  EXPECT_GT(matched, 0u);
}

TEST_F(ReportFromFiles, VerificationJsonCarriesWhatTheFiguresNeedAndTheProvenance) {
  ASSERT_EQ(json_["scenarios"].size(), 2u);
  const auto& a = json_["scenarios"][0];
  const auto& pd = json_["scenarios"][1];
  EXPECT_EQ(a["integrator"], nlohmann::json({{"method", "cvode-adams"}, {"rtol", 1e-7}, {"atol", 1e-9}}));
  EXPECT_EQ(pd["integrator"]["method"], "cvode-bdf");  // the default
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
  EXPECT_NE(std::find(joints.begin(), joints.end(), a["figure_joint"].get<std::string>()), joints.end());
  EXPECT_TRUE(json_["findings"].is_array());
  EXPECT_TRUE(json_["claims"].is_array());
  // The provenance table of the report shows the integrator and its tolerances.
  EXPECT_NE(html_.find("<tr><td>adaptive</td><td>cvode-adams</td><td>1e-07</td><td>1e-09</td><td>1000</td><td>adaptive</td>"),
            std::string::npos);
  EXPECT_NE(html_.find("<tr><td>pd-baseline</td><td>cvode-bdf</td><td>1e-08</td><td>1e-10</td><td>500</td><td>pd</td><td>10, 11, 12, 13, 14, 15, 16</td><td>4</td>"),
            std::string::npos);
}

TEST_F(ReportFromFiles, TheFilesHoldTheNumbersOfTheRunInMemory) {
  const auto& run = outcome_->scenarios[0].run;
  const NumericCsv trace = readNumericCsv((dir_ / "adaptive" / "trace.csv").string());
  const NumericCsv budget = readNumericCsv((dir_ / "adaptive" / "budget.csv").string());
  ASSERT_EQ(trace.rows(), run.trace.size());
  ASSERT_EQ(budget.rows(), run.trace.size());
  const std::string j = json_["scenarios"][0]["figure_joint"];
  const int k = static_cast<int>(std::find(run.joints.begin(), run.joints.end(), j) - run.joints.begin());
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
  std::size_t bad = 0;
  for (std::size_t i = 0; i < run.trace.size(); ++i) {
    const auto& r = run.trace[i];
    bad += !close(trace.column("T")[i], r.T) + !close(trace.column("L")[i], r.L) + !close(trace.column("V")[i], r.V) +
           !close(trace.column("kp_" + j)[i], r.kp[k]) + !close(trace.column("tau_" + j)[i], r.tau[k]) +
           !close(budget.column("tau_cmd_" + j)[i], r.tau_cmd[k]) + !close(budget.column("dV_gain")[i], r.dV_gain) +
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
  EXPECT_NE(html.find("<td>peak energy &lt;stays&gt; under L_lim</td><td>pd-baseline</td><td>peak_energy_J</td>"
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
  EXPECT_EQ(why(v), "DIR/verification.json: scenarios[1].integrator.rtol: missing, expected a number");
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
  EXPECT_EQ(why("t,x\n0,1\n1,2,3\n"), "f.csv: line 3: 3 fields, expected 2 (one per header column)");
  EXPECT_EQ(why("t,x\n0,1\n1,abc\n"), "f.csv: line 3: column 'x' is 'abc', expected a number");
  EXPECT_EQ(why("t,x\n0,1\n1,\n"), "f.csv: line 3: column 'x' is '', expected a number");
  EXPECT_EQ(why("t,x\n0,1\n\n1,2\n"), "f.csv: line 3: 1 fields, expected 2 (one per header column)");
  EXPECT_EQ(why("t,x\n0,1x\n"), "f.csv: line 2: column 'x' is '1x', expected a number");
  EXPECT_EQ(why("", "t"), "f.csv: line 1: no header row (expected comma-separated column names)");
  EXPECT_EQ(why("t,x\n0,1\n", "y"), "f.csv: no column 'y' in the header (expected it there)");
  EXPECT_EQ(why("t,x\n", "x"), "");  // a header and no rows is a trace of no ticks
  EXPECT_EQ(parseNumericCsv("t,x\n", "f.csv").rows(), 0u);
}

}  // namespace
}  // namespace ecpd::reports
