#include "reports/tuning_output.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/parallel.h"
#include "ecpd/version.h"
#include "reports/atomic_file.h"
#include "reports/html.h"
#include "reports/json_array.h"
#include "reports/numeric_csv.h"
#include "reports/plots.h"
#include "reports/simulation_output.h"
#include "reports/verification_output.h"

namespace ecpd::reports {
namespace {

nlohmann::json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json vectorJson(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(numberOrNull(x));
  return a;
}

std::vector<double> asVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// The worst excess of L over L_lim (J, 0 when under) of a run.
double excess(const simulation::RunResult& run, double limit) {
  return std::max(0.0, run.summary.peak_energy_J - limit);
}

nlohmann::json runJson(const simulation::RunResult& run, double limit) {
  const auto& s = run.summary;
  return {{"peak_energy_J", s.peak_energy_J},
          {"energy_margin_J", limit - s.peak_energy_J},
          {"excess_J", excess(run, limit)},
          {"time_over_limit_s", s.time_over_limit_s},
          {"settle_time_s",
           s.settle_time_s ? nlohmann::json(*s.settle_time_s) : nlohmann::json(nullptr)},
          {"max_abs_error_rad", asVector(s.max_abs_error_rad)},
          {"peak_torque_Nm", asVector(s.peak_torque_Nm)}};
}

}  // namespace

std::string tunedYaml(const tuning::TuningSpec& spec, const tuning::TuneOutcome& o) {
  // The tuned training scenario's controller, in the scenario file's key order.
  const nlohmann::json c = controllerJson(o.campaign.scenarios.front().controller);
  YAML::Emitter e;
  e.SetDoublePrecision(17);  // round-trips every double
  e << YAML::Comment(fmt::format("tuned by ecpd {} ({}) from {}: Ipopt {}, {} iterations", kVersion,
                                 kGitRevision, spec.source, o.result.status, o.result.iterations));
  e << YAML::BeginMap << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  for (const char* key :
       {"type", "rate_hz", "kp0", "kd0", "kd_max", "energy_limit", "alpha", "beta", "stability",
        "eta", "gain_rise_rate", "energy_feedback", "torque_limits"}) {
    const nlohmann::json& v = c.at(key);
    e << YAML::Key << key << YAML::Value;
    if (v.is_string())
      e << v.get<std::string>();
    else if (v.is_array())
      e << YAML::Flow << v.get<std::vector<double>>();
    else
      e << v.get<double>();
  }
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
  j["date"] = utcTimestamp();
  j["ipopt"] = {{"status", r.status},
                {"success", r.success},
                {"message", r.message},
                {"iterations", r.iterations},
                {"wall_s", r.wall_s}};
  j["verdict"] = verification::toString(o.verification.verdict);
  j["requirements_verdict"] = verification::toString(o.verification.requirements);
  j["simulations"] = o.simulations;
  j["wall_s"] = o.wall_s;
  // Entry i of a result vector, null where a failed evaluation left it empty.
  auto entry = [](const std::vector<double>& v, std::size_t i) {
    return numberOrNull(i < v.size() ? v[i] : NAN);
  };
  nlohmann::json params = nlohmann::json::array();
  for (std::size_t i = 0; i < o.parameters.size(); ++i) {
    const auto& p = o.parameters[i];
    params.push_back({{"name", p.name},
                      {"lower", p.lower},
                      {"upper", p.upper},
                      {"start", p.start},
                      {"final", entry(r.x_final, i)},
                      {"best", entry(r.x_best, i)},
                      {"tuned", o.tuned[i]}});
  }
  j["parameters"] = params;
  // The constraints at the start and at the tuned point (x_final or x_best, as `tuned`).
  const std::vector<double>& at_tuned =
      o.optimizer_succeeded ? r.constraints_final : r.constraints_best;
  nlohmann::json constraints = nlohmann::json::array();
  for (std::size_t i = 0; i < o.constraints.size(); ++i)
    constraints.push_back({{"name", o.constraints[i].name},
                           {"upper", o.constraints[i].upper},
                           {"start", entry(r.constraints_start, i)},
                           {"tuned", entry(at_tuned, i)}});
  j["constraints"] = constraints;
  j["objective"] = {{"start", numberOrNull(r.objective_start)},
                    {"final", numberOrNull(r.objective_final)},
                    {"best", numberOrNull(r.objective_best)}};
  j["feasibility"] = jsonArray(o.feasibility, [](const auto& f) -> nlohmann::json {
    return {{"scenario", f.scenario},           {"reachable", f.reachable},
            {"joint", f.worst.joint},           {"external_Nm", f.worst.external_Nm},
            {"holding_Nm", f.worst.holding_Nm}, {"effort_Nm", f.worst.effort_Nm},
            {"margin_Nm", f.worst.margin_Nm},   {"message", f.message}};
  });
  j["scenarios"] = jsonArray(o.comparisons, [](const auto& c) -> nlohmann::json {
    return {{"scenario", c.scenario},
            {"set", c.set},
            {"energy_limit_J", c.energy_limit_J},
            {"before", runJson(c.before, c.energy_limit_J)},
            {"after", runJson(c.after, c.energy_limit_J)}};
  });
  j["history"] = jsonArray(r.history, [](const auto& h) -> nlohmann::json {
    return {{"iteration", h.iteration},
            {"objective", numberOrNull(h.objective)},
            {"constraint_violation", numberOrNull(h.constraint_violation)},
            {"wall_s", h.wall_s}};
  });
  j["evaluations"] = jsonArray(r.evaluations, [](const auto& e) -> nlohmann::json {
    return {{"x", vectorJson(e.x)},
            {"objective", numberOrNull(e.objective)},
            {"constraints", vectorJson(e.constraints)},
            {"purpose", e.purpose},
            {"iteration", e.iteration}};
  });
  return j;
}

namespace {

// A field of a JSON object, or an InputError naming the file and the field.
const nlohmann::json& need(const nlohmann::json& j, const std::string& key,
                           const std::string& source, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    throw InputError(
        fmt::format("{}: {}{}: missing", source, where.empty() ? "" : where + ".", key));
  return j.at(key);
}

template <class T>
T get(const nlohmann::json& j, const std::string& key, const std::string& source,
      const std::string& where) {
  const nlohmann::json& v = need(j, key, source, where);
  try {
    return v.get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(fmt::format("{}: {}{}: has the wrong type ({})", source,
                                 where.empty() ? "" : where + ".", key, v.type_name()));
  }
}

nlohmann::json readJson(const std::string& path) {
  const std::string text =
      readInputFile(path, "file (expected the output of `ecpd tune`)", kMaxJsonBytes);
  try {
    return nlohmann::json::parse(text);
  } catch (
      const nlohmann::json::exception& e) {  // a syntax error, or a number out of range (1e400)
    throw InputError(fmt::format("{}: not valid JSON: {}", path, e.what()));
  }
}

std::string settle(const nlohmann::json& v) {
  return v.is_null() ? std::string("never") : fmt::format("{:.3f} s", v.get<double>());
}

}  // namespace

std::string tuningReportFromDirectory(const std::string& dir) {
  const std::string tuning_path = dir + "/tuning.json",
                    verification_path = dir + "/verification/verification.json";
  const nlohmann::json j = readJson(tuning_path);
  const nlohmann::json v = readJson(verification_path);
  // Every file read and checked first; then the panels drawn.
  struct Figure {
    std::string scenario, set, joint;
    double limit;
    std::vector<std::pair<double, double>> pushes;
    NumericCsv before, after;
  };
  const auto& scenarios = need(j, "scenarios", tuning_path, "");
  const auto& listed = need(v, "scenarios", verification_path, "");
  // Each scenario's two traces read and checked on its own thread, into its slot; the first
  // error in tuning.json's order is the one reported, whatever the threads.
  std::vector<Figure> figures(scenarios.size());
  parallelFor(figures.size(), 0, [&](std::size_t k) {
    const std::string where = fmt::format("scenarios[{}]", k);
    Figure& f = figures[k];
    f.scenario = get<std::string>(scenarios[k], "scenario", tuning_path, where);
    f.set = get<std::string>(scenarios[k], "set", tuning_path, where);
    f.limit = get<double>(scenarios[k], "energy_limit_J", tuning_path, where);
    const nlohmann::json* entry = nullptr;
    for (const auto& e : listed)
      if (e.is_object() && e.value("name", "") == f.scenario) entry = &e;
    if (!entry)
      throw InputError(fmt::format("{}: scenarios: '{}' is not listed (tuning.json lists it)",
                                   verification_path, f.scenario));
    f.joint = get<std::string>(*entry, "figure_joint", verification_path, f.scenario);
    for (const auto& d : need(*entry, "disturbance_intervals_s", verification_path, f.scenario))
      f.pushes.emplace_back(d.at(0).get<double>(), d.at(1).get<double>());
    f.before = readNumericCsv(dir + "/before/" + f.scenario + "/trace.csv");
    f.after = readNumericCsv(dir + "/verification/" + f.scenario + "/trace.csv");
    for (const NumericCsv* csv : {&f.before, &f.after})
      for (const std::string& column :
           {std::string("t"), std::string("L"), "q_" + f.joint, "qref_" + f.joint})
        csv->column(column);  // throws naming the file and the column
  });

  std::string params, margins, feasibility, panels, before_after;
  for (const auto& p : need(j, "parameters", tuning_path, ""))
    params +=
        fmt::format("<tr><td>{}</td><td>[{:.6g}, {:.6g}]</td><td>{:.6g}</td><td>{:.6g}</td></tr>\n",
                    escapeHtml(get<std::string>(p, "name", tuning_path, "parameters")),
                    get<double>(p, "lower", tuning_path, "parameters"),
                    get<double>(p, "upper", tuning_path, "parameters"),
                    get<double>(p, "start", tuning_path, "parameters"),
                    get<double>(p, "tuned", tuning_path, "parameters"));
  for (const auto& s : scenarios) {
    const auto& b = need(s, "before", tuning_path, "scenarios");
    const auto& a = need(s, "after", tuning_path, "scenarios");
    margins += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{:.4g}</td><td>{:.4f}</td><td>{:.4f}</td><td>{:.4f}</"
        "td><td>{:.4f}</td><td>{}</td><td>{}</td></tr>\n",
        escapeHtml(s["scenario"].get<std::string>()), escapeHtml(s["set"].get<std::string>()),
        s["energy_limit_J"].get<double>(), get<double>(b, "peak_energy_J", tuning_path, "before"),
        get<double>(a, "peak_energy_J", tuning_path, "after"),
        get<double>(b, "energy_margin_J", tuning_path, "before"),
        get<double>(a, "energy_margin_J", tuning_path, "after"),
        settle(need(b, "settle_time_s", tuning_path, "before")),
        settle(need(a, "settle_time_s", tuning_path, "after")));
  }
  for (const auto& f : need(j, "feasibility", tuning_path, ""))
    feasibility += fmt::format(
        "<li>{}</li>\n", escapeHtml(get<std::string>(f, "message", tuning_path, "feasibility")));

  Panel history{
      "Convergence: objective per Ipopt iteration", "iteration", "objective (normalised)", {},
      {{"objective", {}, "linespoints"}},           {}};
  Panel violation{"Convergence: Ipopt's primal infeasibility (inf_pr, of its slack form)",
                  "iteration",
                  "inf_pr",
                  {},
                  {{"inf_pr", {}, "linespoints"}},
                  {}};
  for (const auto& h : need(j, "history", tuning_path, "")) {
    const auto& obj = need(h, "objective", tuning_path, "history");
    const auto& inf = need(h, "constraint_violation", tuning_path, "history");
    history.x.push_back(get<double>(h, "iteration", tuning_path, "history"));
    history.series[0].y.push_back(obj.is_null() ? NAN : obj.get<double>());
    violation.x.push_back(history.x.back());
    violation.series[0].y.push_back(inf.is_null() ? NAN : inf.get<double>());
  }
  // Every panel of the page drawn at once (plotSvgs: a few gnuplot processes side by side),
  // then placed in order.
  std::vector<Panel> drawn;
  const bool converged_panels = !history.x.empty();
  if (converged_panels) {
    drawn.push_back(std::move(history));
    drawn.push_back(std::move(violation));
  }
  // Per scenario: the text before its panels, and whether it has any (a run with no rows).
  std::vector<std::pair<std::string, bool>> sections;
  for (const Figure& f : figures) {
    // Every row of both runs: plotSvg decimates each series for drawing (plots.h).
    const std::size_t rows = std::min(f.before.rows(), f.after.rows());
    Panel energy{"Energy L = T + U: " + f.scenario,
                 "t (s)",
                 "J",
                 {},
                 {{"L before", {}}, {"L tuned", {}}, {"L_lim", {}}},
                 f.pushes};
    Panel position{"Position of " + f.joint,
                   "t (s)",
                   "rad",
                   {},
                   {{"q before", {}}, {"q tuned", {}}, {"q_ref", {}}},
                   f.pushes};
    const auto &t = f.before.column("t"), &Lb = f.before.column("L"), &La = f.after.column("L");
    const auto &qb = f.before.column("q_" + f.joint), &qa = f.after.column("q_" + f.joint),
               &qr = f.after.column("qref_" + f.joint);
    for (std::size_t i = 0; i < rows; ++i) {
      energy.x.push_back(t[i]);
      energy.series[0].y.push_back(Lb[i]);
      energy.series[1].y.push_back(La[i]);
      energy.series[2].y.push_back(f.limit);
      position.x.push_back(t[i]);
      position.series[0].y.push_back(qb[i]);
      position.series[1].y.push_back(qa[i]);
      position.series[2].y.push_back(qr[i]);
    }
    const std::string before_folder = "before/" + urlSegment(f.scenario),
                      after_folder = "verification/" + urlSegment(f.scenario);
    sections.emplace_back(
        fmt::format(
            "<h3>{} ({})</h3><p>Drawn at the panels' pixel columns ({}); every sample in <a "
            "href=\"{}/trace.csv\">the "
            "start point's trace.csv</a> and <a href=\"{}/trace.csv\">the tuned "
            "trace.csv</a>.</p><div "
            "class=\"panels\">",
            escapeHtml(f.scenario), escapeHtml(f.set), kDecimationNote, escapeHtml(before_folder),
            escapeHtml(after_folder)),
        rows > 0);
    if (rows > 0) {
      drawn.push_back(std::move(energy));
      drawn.push_back(std::move(position));
    }
  }
  const std::vector<std::string> svg = plotSvgs(drawn, 0);
  auto pair = [&](std::size_t first) {
    return "<div class=\"panel\">" + svg[first] + "</div><div class=\"panel\">" + svg[first + 1] +
           "</div>";
  };
  std::size_t next = 0;
  if (converged_panels) panels = pair(0), next = 2;
  for (const auto& [head, has_panels] : sections) {
    before_after += head;
    if (has_panels) before_after += pair(next), next += 2;
    before_after += "</div>\n";
  }
  const auto& ipopt = need(j, "ipopt", tuning_path, "");
  const auto& objective = need(j, "objective", tuning_path, "");
  const bool success = get<bool>(ipopt, "success", tuning_path, "ipopt");
  const auto& tuned_objective =
      need(objective, success ? "final" : "best", tuning_path, "objective");
  const auto& start_objective = need(objective, "start", tuning_path, "objective");
  auto number = [](const nlohmann::json& x) {
    return x.is_null() ? std::string("—") : fmt::format("{:.6g}", x.get<double>());
  };
  return fmt::format(
      R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>ecpd tuning: {name}</title>
<style>{style}</style></head>
<body><h1>ecpd tuning: {name}</h1>
<p class="banner {requirements_class}">Tuned parameters, re-verified: requirements <b>{requirements}</b></p>
<p>The requirements (the energy limit and the stability condition on every training and validation scenario) with
the tuned parameters; regression verdict of the re-verification (every property as its scenario records): <b>{verdict}</b>
(<a href="verification/report.html">the re-verification's report</a>, each requirement per scenario).</p>
<p>Ipopt: <b>{status}</b> after {iterations} iterations. {message} {simulations} simulations, {wall:.1f} s.</p>
<h2>Parameters</h2><table><tr><th>parameter</th><th>bounds</th><th>start</th><th>tuned</th></tr>
{params}</table>
<p>Objective (each term divided by its value at the start point): {obj_start} at the start, {obj_tuned} tuned.</p>
<h2>Energy margins</h2><p>Margin = L_lim − max L over the run (J, L = T + U; negative: over the limit). Settle: from
the end of the last push into the scenario's settle band.</p>
<table><tr><th>scenario</th><th>set</th><th>L_lim (J)</th><th>peak L before</th><th>peak L tuned</th><th>margin before</th><th>margin tuned</th><th>settle before</th><th>settle tuned</th></tr>
{margins}</table>
<h2>Feasibility (checked before optimising)</h2><ul>{feasibility}</ul>
<h2>Convergence</h2><div class="panels">{panels}</div>
<section class="before-after"><h2>Before and after</h2>{before_after}</section>
<p>ecpd {version} ({revision}), {date}; tuning file: {source}.</p></body></html>
)",
      fmt::arg("name", escapeHtml(get<std::string>(j, "tuning", tuning_path, ""))),
      fmt::arg("status", escapeHtml(get<std::string>(ipopt, "status", tuning_path, "ipopt"))),
      fmt::arg("iterations", get<int>(ipopt, "iterations", tuning_path, "ipopt")),
      fmt::arg("message", escapeHtml(get<std::string>(ipopt, "message", tuning_path, "ipopt"))),
      fmt::arg("verdict", escapeHtml(get<std::string>(j, "verdict", tuning_path, ""))),
      fmt::arg("requirements",
               escapeHtml(get<std::string>(j, "requirements_verdict", tuning_path, ""))),
      fmt::arg("style", kReportStyle),
      fmt::arg("requirements_class",
               get<std::string>(j, "requirements_verdict", tuning_path, "") == "held" ? "held"
                                                                                      : "violated"),
      fmt::arg("simulations", get<std::size_t>(j, "simulations", tuning_path, "")),
      fmt::arg("wall", get<double>(j, "wall_s", tuning_path, "")), fmt::arg("params", params),
      fmt::arg("obj_start", number(start_objective)),
      fmt::arg("obj_tuned", number(tuned_objective)), fmt::arg("margins", margins),
      fmt::arg("feasibility", feasibility), fmt::arg("panels", panels),
      fmt::arg("before_after", before_after),
      fmt::arg("version", escapeHtml(get<std::string>(j, "ecpd_version", tuning_path, ""))),
      fmt::arg("revision", escapeHtml(get<std::string>(j, "git_revision", tuning_path, ""))),
      fmt::arg("date", escapeHtml(get<std::string>(j, "date", tuning_path, ""))),
      fmt::arg("source", escapeHtml(get<std::string>(j, "source", tuning_path, ""))));
}

void writeTuningReportFromDirectory(const std::string& dir) {
  requireWritableDirectory(dir);
  writeFileAtomically(dir + "/report.html", tuningReportFromDirectory(dir));
}

void writeTuning(const std::string& dir, const tuning::TuningSpec& spec,
                 const tuning::TuneOutcome& o) {
  prepareOutputDirectory(dir + "/verification");
  // The re-verification's folders and the before/ folders, all independent: one job each, one
  // per core.
  const std::size_t verified = o.verification.scenarios.size();
  parallelFor(verified + o.comparisons.size(), 0, [&](std::size_t k) {
    if (k < verified)
      return writeScenarioFolder(dir + "/verification", o.verification.scenarios[k]);
    // The motion with the start point's parameters (integrated without the power budget, so
    // no budget.csv).
    const auto& c = o.comparisons[k - verified];
    const std::string folder = dir + "/before/" + c.scenario;
    prepareOutputDirectory(folder);
    writeFileAtomically(folder + "/trace.csv", traceCsv(c.before));
    writeFileAtomically(folder + "/summary.json",
                        summaryJson(c.scenario_before, c.before).dump(2) + "\n");
  });
  writeVerificationSummary(dir + "/verification", o.campaign, o.verification);
  writeFileAtomically(dir + "/tuned.yaml", tunedYaml(spec, o));
  writeFileAtomically(dir + "/tuning.json", tuningJson(spec, o).dump(2) + "\n");
  writeTuningReportFromDirectory(dir);
}

}  // namespace ecpd::reports
