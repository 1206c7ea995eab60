#include "reports/verification_output.h"

#include <fmt/format.h>

#include <filesystem>

#include "ecpd/version.h"
#include "reports/atomic_file.h"
#include "reports/plots.h"
#include "reports/simulation_output.h"

#include <openssl/evp.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <set>
#include <sstream>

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

std::string sha256OfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string bytes = text.str();
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

// The joint the figures follow: the settle joint, else the one that moved most.
int jointOfInterest(const verification::ScenarioOutcome& o) {
  const auto& names = o.run.joints;
  if (o.scenario.settle)
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == o.scenario.settle->joint) return static_cast<int>(i);
  int best = 0;
  o.run.summary.max_abs_error_rad.maxCoeff(&best);
  return best;
}

std::string panelsHtml(const verification::ScenarioOutcome& o) {
  const auto& trace = o.run.trace;
  if (trace.empty()) return "<p>(no trace)</p>";
  const int j = jointOfInterest(o);
  const std::string joint = o.run.joints[j];
  const std::size_t stride = std::max<std::size_t>(1, trace.size() / 800);
  std::vector<double> t;
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < trace.size(); i += stride) {
    rows.push_back(i);
    t.push_back(trace[i].t);
  }
  auto series = [&](const std::string& title, auto value) {
    Series s{title, {}, "lines"};
    for (std::size_t i : rows) s.y.push_back(value(trace[i]));
    return s;
  };
  std::vector<std::pair<double, double>> pushes;
  for (const auto& d : o.scenario.disturbances) pushes.emplace_back(d.start, d.end);
  const double limit = o.scenario.controller.law.energy_limit;
  std::vector<Panel> panels;
  panels.push_back({"Energies", "t (s)", "J", t,
                    {series("T (kinetic)", [](const verification::TraceRow& r) { return r.T; }),
                     series("U (controller potential)", [](const verification::TraceRow& r) { return r.U; }),
                     series("L = T + U", [](const verification::TraceRow& r) { return r.L; }),
                     series("L_lim", [limit](const verification::TraceRow&) { return limit; })},
                    pushes});
  panels.push_back({"Gains of " + joint, "t (s)", "N·m/rad, N·m·s/rad", t,
                    {series("K_p", [j](const verification::TraceRow& r) { return r.kp[j]; }),
                     series("K_d", [j](const verification::TraceRow& r) { return r.kd[j]; })},
                    pushes});
  panels.push_back({"Position of " + joint, "t (s)", "rad", t,
                    {series("q", [j](const verification::TraceRow& r) { return r.q[j]; }),
                     series("q_ref", [j](const verification::TraceRow& r) { return r.q_ref[j]; })},
                    pushes});
  panels.push_back({"Torque of " + joint, "t (s)", "N·m", t,
                    {series("τ commanded (the law)", [j](const verification::TraceRow& r) { return r.tau_cmd.size() ? r.tau_cmd[j] : r.tau[j]; }),
                     series("τ applied (effort limits)", [j](const verification::TraceRow& r) { return r.tau[j]; })},
                    pushes});
  // The power budget, integrated from the start: which assumption of the proof moves V.
  Panel budget{"Power budget of V, integrated", "t (s)", "J", t, {}, pushes};
  for (int b = 0; b < verification::kBudgetTerms; ++b) {
    Series s{verification::budgetTermName(b), {}, "lines"};
    double sum = 0.0;
    std::size_t next = 0;
    for (std::size_t i = 0; i < trace.size() && next < rows.size(); ++i) {
      if (i == rows[next]) {
        s.y.push_back(sum);
        ++next;
      }
      sum += trace[i].budget[b];
    }
    budget.series.push_back(s);
  }
  {
    Series s{"gain changes", {}, "lines"};
    double sum = 0.0;
    std::size_t next = 0;
    for (std::size_t i = 0; i < trace.size() && next < rows.size(); ++i) {
      sum += trace[i].dV_gain;
      if (i == rows[next]) {
        s.y.push_back(sum);
        ++next;
      }
    }
    budget.series.push_back(s);
  }
  panels.push_back(budget);
  panels.push_back({"Lyapunov function V (eq. 4.7)", "t (s)", "J", t,
                    {series("V", [](const verification::TraceRow& r) { return r.V; }),
                     series("L_lim", [limit](const verification::TraceRow&) { return limit; })},
                    pushes});
  std::string html = fmt::format("<h2 id=\"{0}\">{0}</h2><p>{1}; figures for {2}; pushes shaded.</p>\n<div class=\"panels\">",
                                 escape(o.scenario.name), escape(o.scenario.source), escape(joint));
  for (const auto& p : panels) html += "<div class=\"panel\">" + plotSvg(p) + "</div>\n";
  return html + "</div>\n";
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
  // Provenance: every input file with its SHA-256, and the date (the only field that changes
  // between two runs on the same inputs).
  std::set<std::string> files{campaign.source};
  for (const auto& o : outcome.scenarios) {
    files.insert(o.scenario.source.substr(0, o.scenario.source.find(": ")));
    files.insert(o.scenario.urdf);
  }
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& f : files) inputs.push_back({{"file", f}, {"sha256", sha256OfFile(f)}});
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  j["provenance"] = {{"inputs", inputs}, {"date", date}};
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

std::string verdictHtml(const nlohmann::json& v, const std::string& panels) {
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
tr.bad td{{background:#fdd}} tr.ok td{{background:#efe}} tr.baseline td{{color:#555}}
.panels{{display:flex;flex-wrap:wrap}} .panel{{margin:4px}}</style></head>
<body><h1>ecpd verification: {campaign}</h1>
<p>Verdict: <b>{verdict}</b> (every property of every subject scenario as its <code>expect</code> says).
ecpd {version} ({revision}). Baselines are shown for comparison and do not count.</p>
<table><tr><th>scenario</th><th>role</th><th>property</th><th>status</th><th>expected</th><th>value</th><th>limit</th><th>evidence</th></tr>
{rows}</table>
<h2>Provenance</h2><pre>{provenance}</pre>
{panels}</body></html>
)",
                     fmt::arg("campaign", escape(v["campaign"].get<std::string>())),
                     fmt::arg("verdict", escape(v["verdict"].get<std::string>())),
                     fmt::arg("version", kVersion), fmt::arg("revision", kGitRevision),
                     fmt::arg("rows", rows), fmt::arg("provenance", escape(v["provenance"].dump(2))),
                     fmt::arg("panels", panels));
}

void writeVerification(const std::string& dir, const verification::Campaign& campaign,
                       const verification::CampaignOutcome& outcome) {
  for (const auto& o : outcome.scenarios) {
    const std::string folder = dir + "/" + o.scenario.name;
    prepareOutputDirectory(folder);
    writeSimulation(folder, o.scenario, o.run);
  }
  const nlohmann::json v = verificationJson(campaign, outcome);
  std::string panels;
  for (const auto& o : outcome.scenarios) panels += panelsHtml(o);
  writeFileAtomically(dir + "/verification.json", v.dump(2) + "\n");
  writeFileAtomically(dir + "/report.html", verdictHtml(v, panels));
}

}  // namespace ecpd::reports
