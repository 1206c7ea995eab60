#include "reports/verification_output.h"

#include <fmt/format.h>

#include <filesystem>

#include "ecpd/version.h"
#include "reports/atomic_file.h"
#include "reports/simulation_output.h"

namespace ecpd::reports {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

nlohmann::json verificationJson(const verification::Campaign& campaign,
                                const verification::CampaignOutcome& outcome) {
  nlohmann::json j;
  j["verdict"] = outcome.verdict;
  j["campaign"] = campaign.name;
  j["source"] = campaign.source;
  j["ecpd_version"] = kVersion;
  j["git_revision"] = kGitRevision;
  j["properties"] = nlohmann::json::array();
  j["scenarios"] = nlohmann::json::array();
  for (const auto& o : outcome.scenarios) {
    for (std::size_t i = 0; i < o.properties.size(); ++i) {
      const auto& p = o.properties[i];
      j["properties"].push_back({{"id", p.id},
                                 {"scenario", p.scenario},
                                 {"role", o.scenario.role},
                                 {"status", p.pass ? "pass" : "fail"},
                                 {"expected", o.expected[i]},
                                 {"value", p.value},
                                 {"limit", p.limit},
                                 {"detail", p.detail}});
    }
    j["scenarios"].push_back({{"name", o.scenario.name},
                              {"file", o.scenario.source},
                              {"role", o.scenario.role},
                              {"summary", summaryJson(o.scenario, o.run)}});
  }
  return j;
}

std::string verdictHtml(const nlohmann::json& v) {
  std::string rows;
  for (const auto& p : v["properties"]) {
    const bool as_expected = p["status"] == p["expected"];
    rows += fmt::format(
        "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.6g}</td><td>{:.6g}</td><td>{}</td></tr>\n",
        p["role"] == "baseline" ? "baseline" : (as_expected ? "ok" : "bad"),
        escape(p["scenario"].get<std::string>()), escape(p["role"].get<std::string>()),
        escape(p["id"].get<std::string>()), escape(p["status"].get<std::string>()),
        escape(p["expected"].get<std::string>()), p["value"].get<double>(), p["limit"].get<double>(),
        escape(p["detail"].get<std::string>()));
  }
  return fmt::format(R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>ecpd verification: {campaign}</title>
<style>body{{font-family:sans-serif;margin:2em}} table{{border-collapse:collapse}}
td,th{{border:1px solid #999;padding:3px 6px;font-size:13px;vertical-align:top}}
tr.bad td{{background:#fdd}} tr.ok td{{background:#efe}} tr.baseline td{{color:#555}}</style></head>
<body><h1>ecpd verification: {campaign}</h1>
<p>Verdict: <b>{verdict}</b> (every property of every subject scenario as its <code>expect</code> says).
ecpd {version} ({revision}). Baselines are shown for comparison and do not count.</p>
<table><tr><th>scenario</th><th>role</th><th>property</th><th>status</th><th>expected</th><th>value</th><th>limit</th><th>evidence</th></tr>
{rows}</table></body></html>
)",
                     fmt::arg("campaign", escape(v["campaign"].get<std::string>())),
                     fmt::arg("verdict", escape(v["verdict"].get<std::string>())),
                     fmt::arg("version", kVersion), fmt::arg("revision", kGitRevision),
                     fmt::arg("rows", rows));
}

void writeVerification(const std::string& dir, const verification::Campaign& campaign,
                       const verification::CampaignOutcome& outcome) {
  for (const auto& o : outcome.scenarios) {
    const std::string folder = dir + "/" + o.scenario.name;
    prepareOutputDirectory(folder);
    writeSimulation(folder, o.scenario, o.run);
  }
  const nlohmann::json v = verificationJson(campaign, outcome);
  writeFileAtomically(dir + "/verification.json", v.dump(2) + "\n");
  writeFileAtomically(dir + "/report.html", verdictHtml(v));
}

}  // namespace ecpd::reports
