#include "reports/tuning_output.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <ctime>

#include "ecpd/version.h"
#include "reports/atomic_file.h"
#include "reports/plots.h"
#include "reports/verification_output.h"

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

nlohmann::json numberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json vectorJson(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(numberOrNull(x));
  return a;
}

std::vector<double> asVector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// The worst excess of L over L_lim (J, 0 when under) of a run.
double excess(const verification::RunResult& run, double limit) { return std::max(0.0, run.summary.peak_energy_J - limit); }

nlohmann::json runJson(const verification::RunResult& run, double limit) {
  const auto& s = run.summary;
  return {{"peak_energy_J", s.peak_energy_J},
          {"energy_margin_J", limit - s.peak_energy_J},
          {"excess_J", excess(run, limit)},
          {"time_over_limit_s", s.time_over_limit_s},
          {"settle_time_s", s.settle_time_s ? nlohmann::json(*s.settle_time_s) : nlohmann::json(nullptr)},
          {"max_abs_error_rad", asVector(s.max_abs_error_rad)},
          {"peak_torque_Nm", asVector(s.peak_torque_Nm)}};
}

std::string isoDate() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return date;
}

}  // namespace

std::string tunedYaml(const tuning::TuningSpec& spec, const tuning::TuneOutcome& o) {
  const auto& c = o.campaign.scenarios.front().controller;  // the tuned training scenario's law
  auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  YAML::Emitter e;
  e.SetDoublePrecision(17);  // round-trips every double
  e << YAML::Comment(fmt::format("tuned by ecpd {} ({}) from {}: Ipopt {}, {} iterations", kVersion, kGitRevision,
                                 spec.source, o.result.status, o.result.iterations));
  e << YAML::BeginMap << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "type" << YAML::Value << "adaptive";
  e << YAML::Key << "rate_hz" << YAML::Value << c.rate_hz;
  e << YAML::Key << "kp0" << YAML::Value << YAML::Flow << vec(c.law.kp0);
  e << YAML::Key << "kd0" << YAML::Value << YAML::Flow << vec(c.law.kd0);
  e << YAML::Key << "kd_max" << YAML::Value << YAML::Flow << vec(c.law.kd_max);
  e << YAML::Key << "energy_limit" << YAML::Value << c.law.energy_limit;
  e << YAML::Key << "alpha" << YAML::Value << c.law.alpha;
  e << YAML::Key << "beta" << YAML::Value << c.law.beta;
  const char* stability = c.stability == controller::Stability::Thesis ? "thesis"
                          : c.stability == controller::Stability::Ros  ? "ros"
                                                                       : "none";
  e << YAML::Key << "stability" << YAML::Value << stability;
  e << YAML::Key << "eta" << YAML::Value << c.eta;
  e << YAML::Key << "gain_rise_rate" << YAML::Value << c.gain_rise_rate;
  e << YAML::Key << "energy_feedback" << YAML::Value
    << (c.energy_feedback == controller::EnergyFeedback::Previous ? "previous" : "consistent");
  e << YAML::Key << "torque_limits" << YAML::Value << (c.torque_limits ? "urdf" : "none");
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

nlohmann::json tuningJson(const tuning::TuningSpec& spec, const tuning::TuneOutcome& o) {
  const auto& r = o.result;
  nlohmann::json j;
  j["tuning"] = spec.name;
  j["source"] = spec.source;
  j["ecpd_version"] = kVersion;
  j["git_revision"] = kGitRevision;
  j["date"] = isoDate();
  j["ipopt"] = {{"status", r.status}, {"success", r.success}, {"message", r.message},
                {"iterations", r.iterations}, {"wall_s", r.wall_s}};
  j["verdict"] = o.verification.verdict;
  j["simulations"] = o.simulations;
  j["wall_s"] = o.wall_s;
  nlohmann::json params = nlohmann::json::array();
  for (std::size_t i = 0; i < o.parameters.size(); ++i) {
    const auto& p = o.parameters[i];
    params.push_back({{"name", p.name}, {"lower", p.lower}, {"upper", p.upper}, {"start", p.start},
                      {"final", numberOrNull(r.x_final.size() > i ? r.x_final[i] : NAN)},
                      {"best", numberOrNull(r.x_best.size() > i ? r.x_best[i] : NAN)}, {"tuned", o.tuned[i]}});
  }
  j["parameters"] = params;
  nlohmann::json constraints = nlohmann::json::array();
  for (std::size_t i = 0; i < o.constraints.size(); ++i)
    constraints.push_back({{"name", o.constraints[i].name}, {"upper", o.constraints[i].upper},
                           {"start", numberOrNull(r.constraints_start.size() > i ? r.constraints_start[i] : NAN)},
                           {"tuned", numberOrNull((o.optimizer_succeeded ? r.constraints_final : r.constraints_best).size() > i
                                                      ? (o.optimizer_succeeded ? r.constraints_final : r.constraints_best)[i]
                                                      : NAN)}});
  j["constraints"] = constraints;
  j["objective"] = {{"start", numberOrNull(r.objective_start)},
                    {"final", numberOrNull(r.objective_final)},
                    {"best", numberOrNull(r.objective_best)}};
  nlohmann::json feas = nlohmann::json::array();
  for (const auto& f : o.feasibility)
    feas.push_back({{"scenario", f.scenario}, {"reachable", f.reachable}, {"joint", f.worst.joint},
                    {"external_Nm", f.worst.external_Nm}, {"holding_Nm", f.worst.holding_Nm},
                    {"effort_Nm", f.worst.effort_Nm}, {"margin_Nm", f.worst.margin_Nm}, {"message", f.message}});
  j["feasibility"] = feas;
  nlohmann::json cmp = nlohmann::json::array();
  for (const auto& c : o.comparisons)
    cmp.push_back({{"scenario", c.scenario}, {"set", c.set}, {"energy_limit_J", c.energy_limit_J},
                   {"before", runJson(c.before, c.energy_limit_J)}, {"after", runJson(c.after, c.energy_limit_J)}});
  j["scenarios"] = cmp;
  nlohmann::json history = nlohmann::json::array();
  for (const auto& h : r.history)
    history.push_back({{"iteration", h.iteration}, {"objective", numberOrNull(h.objective)},
                       {"constraint_violation", numberOrNull(h.constraint_violation)}, {"wall_s", h.wall_s}});
  j["history"] = history;
  nlohmann::json evaluations = nlohmann::json::array();
  for (const auto& e : r.evaluations)
    evaluations.push_back({{"x", vectorJson(e.x)}, {"objective", numberOrNull(e.objective)},
                           {"constraints", vectorJson(e.constraints)}, {"purpose", e.purpose},
                           {"iteration", e.iteration}});
  j["evaluations"] = evaluations;
  return j;
}

namespace {

std::string comparisonPanels(const tuning::ScenarioComparison& c, const verification::Scenario& sc) {
  const auto& a = c.before.trace;
  const auto& b = c.after.trace;
  const std::size_t rows = std::min(a.size(), b.size());
  if (rows == 0) return "<p>(no trace)</p>";
  int j = 0;
  if (sc.settle)
    for (std::size_t i = 0; i < c.after.joints.size(); ++i)
      if (c.after.joints[i] == sc.settle->joint) j = static_cast<int>(i);
  const std::size_t stride = std::max<std::size_t>(1, rows / 800);
  Panel energy{"Energy L = T + U: " + c.scenario, "t (s)", "J", {}, {{"L before", {}}, {"L tuned", {}}, {"L_lim", {}}}, {}};
  Panel position{"Position of " + c.after.joints[j], "t (s)", "rad", {},
                 {{"q before", {}}, {"q tuned", {}}, {"q_ref", {}}}, {}};
  for (const auto& d : sc.disturbances) energy.shaded.emplace_back(d.start, d.end), position.shaded.emplace_back(d.start, d.end);
  for (std::size_t i = 0; i < rows; i += stride) {
    energy.x.push_back(a[i].t);
    energy.series[0].y.push_back(a[i].L);
    energy.series[1].y.push_back(b[i].L);
    energy.series[2].y.push_back(c.energy_limit_J);
    position.x.push_back(a[i].t);
    position.series[0].y.push_back(a[i].q[j]);
    position.series[1].y.push_back(b[i].q[j]);
    position.series[2].y.push_back(b[i].q_ref[j]);
  }
  return "<div class=\"panel\">" + plotSvg(energy) + "</div><div class=\"panel\">" + plotSvg(position) + "</div>";
}

std::string tuningHtml(const nlohmann::json& j, const tuning::TuneOutcome& o) {
  std::string params, margins, feasibility, panels;
  for (const auto& p : j["parameters"])
    params += fmt::format("<tr><td>{}</td><td>[{:.6g}, {:.6g}]</td><td>{:.6g}</td><td>{:.6g}</td></tr>\n",
                          escape(p["name"].get<std::string>()), p["lower"].get<double>(), p["upper"].get<double>(),
                          p["start"].get<double>(), p["tuned"].get<double>());
  auto settle = [](const nlohmann::json& v) {
    return v.is_null() ? std::string("never") : fmt::format("{:.3f} s", v.get<double>());
  };
  for (const auto& s : j["scenarios"]) {
    const auto& b = s["before"];
    const auto& a = s["after"];
    margins += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{:.4g}</td><td>{:.4f}</td><td>{:.4f}</td><td>{:.4f}</td><td>{:.4f}</td><td>{}</td><td>{}</td></tr>\n",
        escape(s["scenario"].get<std::string>()), escape(s["set"].get<std::string>()), s["energy_limit_J"].get<double>(),
        b["peak_energy_J"].get<double>(), a["peak_energy_J"].get<double>(), b["energy_margin_J"].get<double>(),
        a["energy_margin_J"].get<double>(), settle(b["settle_time_s"]), settle(a["settle_time_s"]));
  }
  for (const auto& f : j["feasibility"])
    feasibility += fmt::format("<li>{}</li>\n", escape(f["message"].get<std::string>()));
  Panel history{"Convergence: objective per Ipopt iteration", "iteration", "objective (normalised)", {}, {{"objective", {}, "linespoints"}}, {}};
  Panel violation{"Convergence: constraint violation per iteration", "iteration", "J (inf_pr)", {}, {{"violation", {}, "linespoints"}}, {}};
  for (const auto& h : o.result.history) {
    history.x.push_back(h.iteration);
    history.series[0].y.push_back(h.objective);
    violation.x.push_back(h.iteration);
    violation.series[0].y.push_back(h.constraint_violation);
  }
  if (!history.x.empty())
    panels += "<div class=\"panel\">" + plotSvg(history) + "</div><div class=\"panel\">" + plotSvg(violation) + "</div>";
  std::string before_after;
  for (std::size_t k = 0; k < o.comparisons.size(); ++k)
    before_after += "<h3>" + escape(o.comparisons[k].scenario) + " (" + o.comparisons[k].set + ")</h3><div class=\"panels\">" +
                    comparisonPanels(o.comparisons[k], o.campaign.scenarios[k]) + "</div>\n";
  return fmt::format(R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>ecpd tuning: {name}</title>
<style>body{{font-family:sans-serif;margin:2em}} table{{border-collapse:collapse}}
td,th{{border:1px solid #999;padding:3px 6px;font-size:13px}} .panels{{display:flex;flex-wrap:wrap}} .panel{{margin:4px}}</style></head>
<body><h1>ecpd tuning: {name}</h1>
<p>Ipopt: <b>{status}</b> after {iterations} iterations. {message}</p>
<p>Re-verification of the tuned parameters on training and validation scenarios: verdict <b>{verdict}</b>
(<a href="verification/report.html">its report</a>). {simulations} simulations, {wall:.1f} s.</p>
<h2>Parameters</h2><table><tr><th>parameter</th><th>bounds</th><th>start</th><th>tuned</th></tr>
{params}</table>
<p>Objective (normalised at the start point): {obj_start:.6g} at the start, {obj_tuned:.6g} tuned.</p>
<h2>Energy margins</h2><p>Margin = L_lim − max L (J; negative: over the limit). Settle: from the end of the last push
into the scenario's settle band.</p>
<table><tr><th>scenario</th><th>set</th><th>L_lim (J)</th><th>peak L before</th><th>peak L tuned</th><th>margin before</th><th>margin tuned</th><th>settle before</th><th>settle tuned</th></tr>
{margins}</table>
<h2>Feasibility (checked before optimising)</h2><ul>{feasibility}</ul>
<h2>Convergence</h2><div class="panels">{panels}</div>
<h2>Before and after</h2>{before_after}
<p>ecpd {version} ({revision}), {date}; inputs: {source}.</p></body></html>
)",
                     fmt::arg("name", escape(j["tuning"].get<std::string>())),
                     fmt::arg("status", escape(o.result.status)), fmt::arg("iterations", o.result.iterations),
                     fmt::arg("message", escape(o.result.message)),
                     fmt::arg("verdict", escape(o.verification.verdict)), fmt::arg("simulations", o.simulations),
                     fmt::arg("wall", o.wall_s), fmt::arg("params", params),
                     fmt::arg("obj_start", o.result.objective_start),
                     fmt::arg("obj_tuned", o.optimizer_succeeded ? o.result.objective_final : o.result.objective_best),
                     fmt::arg("margins", margins), fmt::arg("feasibility", feasibility), fmt::arg("panels", panels),
                     fmt::arg("before_after", before_after), fmt::arg("version", kVersion),
                     fmt::arg("revision", kGitRevision), fmt::arg("date", j["date"].get<std::string>()),
                     fmt::arg("source", escape(j["source"].get<std::string>())));
}

}  // namespace

void writeTuning(const std::string& dir, const tuning::TuningSpec& spec, const tuning::TuneOutcome& o) {
  prepareOutputDirectory(dir + "/verification");
  writeVerification(dir + "/verification", o.campaign, o.verification);
  const nlohmann::json j = tuningJson(spec, o);
  writeFileAtomically(dir + "/tuned.yaml", tunedYaml(spec, o));
  writeFileAtomically(dir + "/tuning.json", j.dump(2) + "\n");
  writeFileAtomically(dir + "/report.html", tuningHtml(j, o));
}

}  // namespace ecpd::reports
