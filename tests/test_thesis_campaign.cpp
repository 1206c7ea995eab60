// End to end: `ecpd verify` on the bundled thesis campaign (no argument) passes as its `expect`
// entries record, writes a report with six panels per scenario, the computed findings and the
// thesis's claims, and `ecpd report` rebuilds it byte for byte. About a minute on 2 cores.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/browser_check.h"

namespace {

namespace fs = std::filesystem;

using ecpd::testing::slurp;

int run(const std::string& args) {
  const int status =
      std::system((std::string(ECPD_BINARY) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ThesisCampaign, PassesAsRecordedAndReportsFindingsAndClaims) {
  const fs::path out =
      fs::temp_directory_path() / ("ecpd_thesis_campaign_" + std::to_string(::getpid()));
  ASSERT_EQ(run("verify --out " + out.string()), 0);
  const nlohmann::json v = nlohmann::json::parse(slurp(out / "verification.json"));
  EXPECT_EQ(v["verdict"], "pass");
  // The requirements verdict is the reviewer's: the energy limit fails on subject scenarios
  // (recorded, with reasons), so it is violated while the regression verdict passes.
  EXPECT_EQ(v["requirements_verdict"], "violated");
  std::size_t accepted = 0;
  for (const auto& p : v["properties"]) {
    if (p["expected"] == "fail") {
      EXPECT_FALSE(p["why"].get<std::string>().empty()) << p["scenario"] << " " << p["id"];
      accepted += p["status"] == "fail";
    }
  }
  EXPECT_GT(accepted, 0u);
  const std::size_t scenarios = v["scenarios"].size();
  EXPECT_EQ(scenarios, 23u);
  const std::string html = slurp(out / "report.html");
  EXPECT_EQ(count(html, "<svg"), 6 * scenarios);
  EXPECT_LE(html.size(), 1500000u);  // decimated for drawing (issue 12: ≤ 1.5 MB)
  EXPECT_NE(html.find("Requirements: <b>violated</b>"), std::string::npos);
  // Every panel has a box in Chromium; a screenshot of the top of the page is kept.
  std::string error;
  const auto boxes = ecpd::testing_support::renderedPanelBoxes(out / "report.html", &error);
  EXPECT_EQ(boxes.size(), 6 * scenarios) << error;
  EXPECT_EQ(ecpd::testing_support::emptyBoxes(boxes), 0u);
  // The page fits a 1400 px window: the scenario × property matrix's ids may break after their
  // underscores. Negative twin: the same page without those break opportunities is wider.
  EXPECT_LE(ecpd::testing_support::renderedPageWidth(out / "report.html", &error), 1400.0) << error;
  {
    std::string unbreakable = html;
    for (std::size_t at; (at = unbreakable.find("<wbr>")) != std::string::npos;)
      unbreakable.erase(at, 5);
    std::ofstream(out / "unbreakable.html", std::ios::binary) << unbreakable;
    EXPECT_GT(ecpd::testing_support::renderedPageWidth(out / "unbreakable.html", &error), 1400.0)
        << error;
    fs::remove(out / "unbreakable.html");
  }
  EXPECT_TRUE(ecpd::testing_support::screenshot(
      out / "report.html", ecpd::testing_support::artefactDir() / "thesis-campaign-report.png"));

  // The findings are computed: Algorithm 1 with s < 0 raises the gains on the probe scenario,
  // and L_ctrl departs from L at the reference step (with energy_feedback: previous).
  bool algorithm1 = false, lctrl = false;
  for (const auto& f : v["findings"]) {
    if (f["id"] == "algorithm1_negative_s" && f["scenario"] == "sim-elbow-adaptive-30N-algorithm1")
      algorithm1 = f["value"].get<double>() > 0 &&
                   f["text"].get<std::string>().find("rose on 0 ") == std::string::npos;
    if (f["id"] == "lctrl_departure_after_reference_step") lctrl = f["value"].get<double>() > 0.1;
  }
  EXPECT_TRUE(algorithm1);
  EXPECT_TRUE(lctrl);
  // Every claim is checked on a run, and both outcomes occur (the report is not a rubber stamp).
  std::size_t holds = 0, fails = 0;
  for (const auto& c : v["claims"]) (c["holds"].get<bool>() ? holds : fails) += 1;
  EXPECT_EQ(holds + fails, 18u);
  EXPECT_GT(holds, 0u);
  EXPECT_GT(fails, 0u);
  EXPECT_NE(html.find("The thesis's claims beside ecpd's"), std::string::npos);

  // `ecpd report` rebuilds the same bytes from the files.
  fs::remove(out / "report.html");
  ASSERT_EQ(run("report " + out.string()), 0);
  EXPECT_EQ(slurp(out / "report.html"), html);
  fs::remove_all(out);
}

}  // namespace
