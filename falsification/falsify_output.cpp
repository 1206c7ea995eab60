#include "falsification/falsify_output.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/errors.h"
#include "ecpd/version.h"
#include "reports/atomic_file.h"
#include "reports/html.h"
#include "reports/plots.h"
#include "reports/simulation_output.h"
#include "reports/verification_output.h"
#include "simulation/closed_loop.h"

namespace ecpd::falsification {
namespace {

using nlohmann::json;
using reports::escapeHtml;

json valueJson(const Dimension& d, double v) {
  return d.categorical() ? json(valueText(d, v)) : json(v);
}

json parametersJson(const FalsifySpec& spec, const std::vector<double>& u) {
  const Member m = memberAt(spec, u);
  json p = json::object();
  for (std::size_t i = 0; i < spec.dims.size(); ++i)
    if (spec.dims[i].drawn()) p[spec.dims[i].name] = valueJson(spec.dims[i], m.values[i]);
  return p;
}

std::string counterexampleFile(std::size_t id) {
  return fmt::format("counterexamples/{:04d}.yaml", id);
}

std::vector<double> okRobustness(const FalsifyOutcome& o) {
  std::vector<double> rho;
  for (const auto& r : o.samples)
    if (r.status == "ok") rho.push_back(r.robustness);
  std::sort(rho.begin(), rho.end());
  return rho;
}

double quantile(const std::vector<double>& sorted, double p) {  // nearest rank
  const std::size_t k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, k == 0 ? 0 : k - 1)];
}

struct Histogram {
  std::vector<double> edges;
  std::vector<std::size_t> counts;
};

Histogram histogram(const std::vector<double>& sorted, std::size_t bins = 20) {
  Histogram h;
  if (sorted.empty()) return h;
  double lo = sorted.front(), hi = sorted.back();
  if (hi - lo < 1e-9) {
    lo -= 0.5e-3;
    hi += 0.5e-3;
  }
  for (std::size_t b = 0; b <= bins; ++b)
    h.edges.push_back(lo + (hi - lo) * static_cast<double>(b) / static_cast<double>(bins));
  h.counts.assign(bins, 0);
  for (double v : sorted)
    ++h.counts[std::min(
        bins - 1, static_cast<std::size_t>((v - lo) / (hi - lo) * static_cast<double>(bins)))];
  return h;
}

std::string describeMember(const FalsifySpec& spec, const std::vector<double>& u) {
  const Member m = memberAt(spec, u);
  std::string text;
  for (std::size_t i = 0; i < spec.dims.size(); ++i) {
    const Dimension& d = spec.dims[i];
    if (!d.drawn()) continue;
    text += (text.empty() ? "" : ", ") + d.name + " = " + valueText(d, m.values[i]) +
            (d.unit.empty() ? "" : " " + d.unit);
  }
  return text.empty() ? "the base scenario" : text;
}

std::string hostName() {
  char host[256] = {};
  return ::gethostname(host, sizeof host - 1) == 0 ? std::string(host) : std::string("unknown");
}

// The joint the worst case's panels follow: the push's tangent joint, else the one that moved most.
std::string figureJoint(const simulation::Scenario& sc, const simulation::RunResult& run) {
  for (const auto& d : sc.disturbances)
    if (!d.tangent_of.empty()) return d.tangent_of;
  int best = 0;
  if (run.summary.max_abs_error_rad.size() > 0) run.summary.max_abs_error_rad.maxCoeff(&best);
  return run.joints.at(static_cast<std::size_t>(best));
}

std::vector<reports::Panel> worstPanels(const simulation::Scenario& sc,
                                        const simulation::RunResult& run) {
  const std::size_t n = run.trace.size(), stride = std::max<std::size_t>(1, n / 800);
  const std::string joint = figureJoint(sc, run);
  const auto at = std::find(run.joints.begin(), run.joints.end(), joint);
  const Eigen::Index j = at - run.joints.begin();
  std::vector<double> t;
  auto series = [](const char* title) { return reports::Series{title, {}, "lines"}; };
  reports::Series T = series("T (kinetic)"), U = series("U (controller potential)"),
                  L = series("L = T + U"), lim = series("L_lim"), q = series("q"),
                  qref = series("q_ref"), kp = series("K_p"), kd = series("K_d"),
                  tau = series("τ applied");
  for (std::size_t i = 0; i < n; i += stride) {
    const auto& row = run.trace[i];
    t.push_back(row.t);
    T.y.push_back(row.T);
    U.y.push_back(row.U);
    L.y.push_back(row.L);
    lim.y.push_back(sc.controller.law.energy_limit);
    q.y.push_back(row.q[j]);
    qref.y.push_back(row.q_ref[j]);
    kp.y.push_back(row.kp[j]);
    kd.y.push_back(row.kd[j]);
    tau.y.push_back(row.tau[j]);
  }
  std::vector<std::pair<double, double>> pushes;
  for (const auto& d : sc.disturbances) pushes.emplace_back(d.start, d.end);
  return {{"Worst case: energies", "t (s)", "J", t, {T, U, L, lim}, pushes},
          {"Worst case: position of " + joint, "t (s)", "rad", t, {q, qref}, pushes},
          {"Worst case: gains of " + joint, "t (s)", "N·m/rad, N·m·s/rad", t, {kp, kd}, pushes},
          {"Worst case: torque of " + joint, "t (s)", "N·m", t, {tau}, pushes}};
}

std::vector<reports::Panel> distributionPanels(const FalsifySpec& spec, const FalsifyOutcome& o) {
  std::vector<reports::Panel> panels;
  const std::vector<double> rho = okRobustness(o);
  if (rho.empty()) return panels;
  const Histogram h = histogram(rho);
  reports::Panel hist{
      "Robustness of the sampled runs (ρ < 0: violation)", "ρ (J)", "runs", {}, {}, {}};
  reports::Series counts{"runs per bin", {}, "boxes"};
  for (std::size_t b = 0; b < h.counts.size(); ++b) {
    hist.x.push_back(0.5 * (h.edges[b] + h.edges[b + 1]));
    counts.y.push_back(static_cast<double>(h.counts[b]));
  }
  hist.series.push_back(counts);
  panels.push_back(hist);
  for (std::size_t i = 0; i < spec.dims.size(); ++i) {
    const Dimension& d = spec.dims[i];
    if (!d.drawn()) continue;
    std::string xlabel = d.name + (d.unit.empty() ? "" : " (" + d.unit + ")");
    if (d.categorical()) {
      xlabel += ":";
      for (std::size_t c = 0; c < d.choices.size(); ++c)
        xlabel += fmt::format(" {} = {}", c, d.choices[c]);
    }
    reports::Panel p{"Robustness against " + d.name, xlabel, "ρ (J)", {}, {}, {}};
    reports::Series points{"sampled run", {}, "points pt 7 ps 0.5"}, zero{"ρ = 0", {}, "lines"};
    for (const auto& r : o.samples) {
      if (r.status != "ok") continue;
      p.x.push_back(memberAt(spec, r.u).values[i]);
      points.y.push_back(r.robustness);
      zero.y.push_back(0.0);
    }
    p.series = {points, zero};
    panels.push_back(p);
  }
  return panels;
}

std::string svgBlock(const std::vector<std::string>& svgs) {
  std::string html;
  for (const auto& s : svgs) html += "<div class=\"panel\">" + s + "</div>\n";
  return html;
}

}  // namespace

std::string coverageStatement(const FalsifySpec& spec, const FalsifyOutcome& o) {
  const std::size_t valid = spec.runs - o.failed;
  const std::string conf = fmt::format("{:g} %", 100.0 * spec.confidence);
  std::string bound = o.violation_probability_upper
                          ? fmt::format(
                                "P(violation) ≤ {:.3g} at {} (one-sided Clopper–Pearson over the "
                                "sampling distribution)",
                                *o.violation_probability_upper, conf)
                          : std::string("no bound (every sampled run failed)");
  std::string text;
  if (o.worst && o.worst->robustness < 0.0) {
    text = fmt::format("Violation: ρ = {:.4f} J (peak L = {:.4f} J) at {} ({} run {}). ",
                       o.worst->robustness, o.worst->peak_energy_J,
                       describeMember(spec, o.worst->u), o.worst->phase, o.worst->id);
    text += fmt::format("{} sampled runs, {} violation{}: {}.", valid, o.violations,
                        o.violations == 1 ? "" : "s", bound);
  } else if (o.worst) {
    text = fmt::format(
        "{} runs, no violation: {}. Smallest robustness found (sampling and search): ρ = {:.4f} J "
        "at {}.",
        valid, bound, o.worst->robustness, describeMember(spec, o.worst->u));
  } else {
    text = "Every run failed: no statement.";
  }
  if (o.failed)
    text += fmt::format(" {} sampled run{} failed (integrator or model) and {} not counted.",
                        o.failed, o.failed == 1 ? "" : "s", o.failed == 1 ? "is" : "are");
  return text;
}

json falsificationJson(const FalsifySpec& spec, const FalsifyOutcome& o) {
  json j;
  j["name"] = spec.name;
  std::string requirement;
  for (const auto& r : spec.requirements) requirement += (requirement.empty() ? "" : ", ") + r;
  j["requirement"] = requirement;
  j["runs"] = spec.runs;
  j["violations"] = o.violations;
  j["failed_runs"] = o.failed;
  j["confidence"] = spec.confidence;
  j["violation_probability_upper"] =
      o.violation_probability_upper ? json(*o.violation_probability_upper) : json(nullptr);
  j["statement"] = coverageStatement(spec, o);
  j["design"] = {
      {"design", spec.design}, {"seed", spec.seed}, {"dimensions", spec.drawnDims().size()}};
  json cls = json::array();
  for (const auto& d : spec.dims) {
    if (!d.drawn()) continue;
    json e = {{"name", d.name}, {"unit", d.unit}};
    if (d.categorical())
      e["choices"] = d.choices;
    else
      e["range"] = {d.lo, d.hi};
    cls.push_back(e);
  }
  j["class"] = cls;
  if (o.worst) {
    j["worst"] = {{"robustness", o.worst->robustness},
                  {"peak_energy_J", o.worst->peak_energy_J},
                  {"scenario_file", "worst/scenario.yaml"},
                  {"phase", o.worst->phase},
                  {"id", o.worst->id},
                  {"parameters", parametersJson(spec, o.worst->u)}};
  } else {
    j["worst"] = nullptr;
  }
  std::size_t evaluations = 0;
  double best = INFINITY;
  json starts = json::array();
  for (const auto& s : o.starts) {
    evaluations += s.evaluations;
    best = std::min(best, s.best_robustness);
    starts.push_back({{"from_run", s.from_id},
                      {"evaluations", s.evaluations},
                      {"best_robustness", s.best_robustness},
                      {"best_run", s.best_id}});
  }
  j["search"] = {{"evaluations", evaluations},
                 {"budget", spec.evaluations},
                 {"algorithm", "nlopt LN_" + spec.algorithm},
                 {"best_robustness", o.starts.empty() ? json(nullptr) : json(best)},
                 {"starts", starts}};
  const std::vector<double> rho = okRobustness(o);
  if (!rho.empty()) {
    double sum = 0.0;
    for (double v : rho) sum += v;
    const Histogram h = histogram(rho);
    j["robustness_distribution"] = {{"unit", "J"},
                                    {"min", rho.front()},
                                    {"p05", quantile(rho, 0.05)},
                                    {"p25", quantile(rho, 0.25)},
                                    {"median", quantile(rho, 0.5)},
                                    {"p75", quantile(rho, 0.75)},
                                    {"p95", quantile(rho, 0.95)},
                                    {"max", rho.back()},
                                    {"mean", sum / static_cast<double>(rho.size())},
                                    {"histogram", {{"edges", h.edges}, {"counts", h.counts}}}};
  } else {
    j["robustness_distribution"] = nullptr;
  }
  json files = json::array();
  for (const auto& r : o.samples)
    if (r.status == "ok" && r.robustness < 0.0) files.push_back(counterexampleFile(r.id));
  j["counterexamples"] = files;
  j["provenance"] = {{"ecpd_version", kVersion},
                     {"git_revision", kGitRevision},
                     {"spec", spec.source},
                     {"base", spec.base_source},
                     {"date", reports::utcTimestamp()},
                     {"host", hostName()},
                     {"wall_s", o.wall_s},
                     {"threads", o.threads},
                     {"ranks", o.ranks},
                     {"resumed_runs", o.resumed}};
  return j;
}

void writeFalsification(const std::string& dir, const FalsifySpec& spec, const FalsifyOutcome& o) {
  namespace fs = std::filesystem;
  const json j = falsificationJson(spec, o);
  fs::remove_all(fs::path(dir) / "worst");
  fs::remove_all(fs::path(dir) / "counterexamples");

  // Counterexamples: every violating sampled run, and a campaign for `ecpd verify`.
  std::vector<std::string> listed;
  for (const auto& r : o.samples) {
    if (r.status != "ok" || r.robustness >= 0.0) continue;
    fs::create_directories(fs::path(dir) / "counterexamples");
    const DrawnScenario d = buildScenario(spec, memberAt(spec, r.u), runName(spec, r.id));
    reports::writeFileAtomically(dir + "/" + counterexampleFile(r.id), d.yaml);
    listed.push_back(fs::path(counterexampleFile(r.id)).filename().string());
  }

  std::string worst_html;
  if (o.worst) {
    fs::create_directories(fs::path(dir) / "worst");
    const DrawnScenario d =
        buildScenario(spec, memberAt(spec, o.worst->u), runName(spec, o.worst->id));
    reports::writeFileAtomically(dir + "/worst/scenario.yaml", d.yaml);
    const simulation::RunResult run = simulation::runScenario(d.scenario);
    if (run.summary.peak_energy_J != o.worst->peak_energy_J)
      throw NumericalError(fmt::format(
          "the worst case (run {}) does not reproduce: peak L {:.17g} J, recorded {:.17g} J",
          o.worst->id, run.summary.peak_energy_J, o.worst->peak_energy_J));
    reports::writeSimulation(dir + "/worst", d.scenario, run);
    if (o.worst->robustness < 0.0) listed.push_back("../worst/scenario.yaml");
    worst_html = svgBlock(reports::plotSvgs(worstPanels(d.scenario, run)));
  }
  if (!listed.empty()) {
    fs::create_directories(fs::path(dir) / "counterexamples");
    std::string campaign =
        "# The counterexamples of an ecpd falsify run: `ecpd verify` on this file re-runs each.\n"
        "name: " +
        safeName(spec) + "-counterexamples\nscenarios:\n";
    for (const auto& f : listed) campaign += "  - " + f + "\n";
    reports::writeFileAtomically(dir + "/counterexamples/campaign.yaml", campaign);
  }
  reports::writeFileAtomically(dir + "/falsification.json", j.dump(2) + "\n");

  // report.html: the statement first, then the distribution, the projections, the worst case.
  const std::string distribution = svgBlock(reports::plotSvgs(distributionPanels(spec, o)));
  std::string rows;
  for (const auto& d : spec.dims) {
    if (!d.drawn()) continue;
    std::string range;
    if (d.categorical())
      for (const auto& c : d.choices) range += (range.empty() ? "" : ", ") + c;
    else
      range = fmt::format("[{:g}, {:g}]", d.lo, d.hi);
    rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", escapeHtml(d.name),
                        escapeHtml(range), escapeHtml(d.unit));
  }
  std::string ce;
  for (const auto& f : j["counterexamples"])
    ce += "<li>" + escapeHtml(f.get<std::string>()) + "</li>";
  std::string starts;
  for (const auto& s : o.starts)
    starts += fmt::format("<tr><td>{}</td><td>{}</td><td>{:.4f}</td><td>{}</td></tr>\n", s.from_id,
                          s.evaluations, s.best_robustness, s.best_id);
  const std::string html = fmt::format(
      R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>ecpd falsification: {name}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1400px}} table{{border-collapse:collapse}}
td,th{{border:1px solid #999;padding:3px 6px;font-size:13px}} .statement{{font-size:17px;padding:10px;border:2px solid {color};background:{bg}}}
.panel{{display:inline-block;margin:4px}} .panel svg{{width:640px;height:300px}}</style></head><body>
<h1>Falsification: {name}</h1>
<p class="statement">{statement}</p>
<p>Requirement: {requirement} (robustness ρ = L_lim − max<sub>t</sub> L, J; ρ &lt; 0 is a violation). Design: {design},
{runs} runs, seed {seed}; search: NLopt LN_{algorithm} from the {nstarts} best samples, {evals} evaluations.
Base scenario: {base}.</p>
<h2>The class</h2>
<table><tr><th>drawn parameter</th><th>range or choices</th><th>unit</th></tr>
{rows}</table>
<h2>Robustness of the sampled runs, and its projection on each drawn parameter</h2>
{distribution}
<h2>Worst case</h2>
<p>{worst}</p>
{worst_html}
<h2>Search</h2>
<table><tr><th>from run</th><th>evaluations</th><th>best ρ (J)</th><th>best run</th></tr>
{starts}</table>
<h2>Counterexamples (violating sampled runs; each reproduces with <code>ecpd simulate</code>)</h2>
<ul>{ce}</ul>
<h2>Provenance</h2>
<pre>{provenance}</pre>
</body></html>
)",
      fmt::arg("name", escapeHtml(spec.name)),
      fmt::arg("statement", escapeHtml(coverageStatement(spec, o))),
      fmt::arg("color", o.worst && o.worst->robustness < 0 ? "#c00" : "#080"),
      fmt::arg("bg", o.worst && o.worst->robustness < 0 ? "#fdd" : "#efe"),
      fmt::arg("requirement", escapeHtml(j["requirement"].get<std::string>())),
      fmt::arg("design", escapeHtml(spec.design)), fmt::arg("runs", spec.runs),
      fmt::arg("seed", spec.seed), fmt::arg("algorithm", escapeHtml(spec.algorithm)),
      fmt::arg("nstarts", o.starts.size()),
      fmt::arg("evals", j["search"]["evaluations"].get<std::size_t>()),
      fmt::arg("base", escapeHtml(spec.base_source)), fmt::arg("rows", rows),
      fmt::arg("distribution", distribution),
      fmt::arg("worst", o.worst ? escapeHtml(fmt::format(
                                      "ρ = {:.4f} J, peak L = {:.4f} J, {} run {}: {}; scenario "
                                      "file worst/scenario.yaml",
                                      o.worst->robustness, o.worst->peak_energy_J, o.worst->phase,
                                      o.worst->id, describeMember(spec, o.worst->u)))
                                : std::string("none (every run failed)")),
      fmt::arg("worst_html", worst_html), fmt::arg("starts", starts), fmt::arg("ce", ce),
      fmt::arg("provenance", escapeHtml(j["provenance"].dump(2))));
  reports::writeFileAtomically(dir + "/report.html", html);
}

}  // namespace ecpd::falsification
