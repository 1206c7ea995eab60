#include "reports/verification_report.h"

#include "reports/html.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "common/errors.h"
#include "common/input_file.h"
#include "common/parallel.h"
#include "reports/atomic_file.h"
#include "reports/numeric_csv.h"
#include "reports/plots.h"
#include "simulation/closed_loop.h"

namespace ecpd::reports {
namespace {

using nlohmann::json;

// A value inside a JSON document read from `file`, reached by `path` (e.g.
// "scenarios[1].integrator.rtol"). Every typed read names the file and the path when the value
// is missing or of the wrong type.
class Field {
 public:
  Field(const json* value, std::string path, const std::string& file)
      : value_(value), path_(std::move(path)), file_(&file) {}

  Field operator[](const char* key) const {
    if (!value_ || !value_->is_object()) fail("an object");
    const auto it = value_->find(key);
    return Field(it == value_->end() ? nullptr : &*it, path_.empty() ? key : path_ + "." + key,
                 *file_);
  }
  std::vector<Field> items() const {
    if (!value_ || !value_->is_array()) fail("an array");
    std::vector<Field> out;
    for (std::size_t i = 0; i < value_->size(); ++i)
      out.emplace_back(&(*value_)[i], fmt::format("{}[{}]", path_, i), *file_);
    return out;
  }
  std::string str() const {
    if (!value_ || !value_->is_string()) fail("a string");
    return value_->get<std::string>();
  }
  double num() const {
    if (!value_ || !value_->is_number()) fail("a number");
    return value_->get<double>();
  }
  std::optional<double> numOrNull() const {  // NaN and absent quantities are written as null
    if (value_ && value_->is_null()) return std::nullopt;
    if (!value_ || !value_->is_number()) fail("a number or null");
    return value_->get<double>();
  }
  bool boolean() const {
    if (!value_ || !value_->is_boolean()) fail("true or false");
    return value_->get<bool>();
  }
  std::vector<double> numbers() const {
    std::vector<double> out;
    for (const Field& f : items()) out.push_back(f.num());
    return out;
  }
  [[noreturn]] void fail(const std::string& expected) const {
    const std::string where = path_.empty() ? "the top level" : path_;
    const std::string is = value_ ? std::string("is ") + value_->type_name() : "missing";
    throw InputError(fmt::format("{}: {}: {}, expected {}", *file_, where, is, expected));
  }

 private:
  const json* value_;
  std::string path_;
  const std::string* file_;
};

json readJson(const std::string& path, const std::string& expected) {
  const std::string text = readInputFile(path, "file (expected " + expected + ")", kMaxJsonBytes);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // a syntax error, or a number out of range (1e400)
    std::string why = e.what();
    if (const auto at = why.find("] ");
        why.rfind("[json.exception", 0) == 0 && at != std::string::npos)
      why = why.substr(at + 2);
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw InputError(fmt::format("{}: not valid JSON ({}; expected {})", path, why, expected));
  }
}

std::string number(const std::optional<double>& x) {  // the verdict table's numbers
  return x ? fmt::format("{:.6g}", *x) : "—";
}

std::string gains(const Field& f) {  // a per-joint vector: one number when every joint has it
  const std::vector<double> v = f.numbers();
  if (!v.empty() && std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); }))
    return fmt::format("{:g}", v.front());
  return fmt::format("{:g}", fmt::join(v, ", "));
}

// The class of a property's cell or row: a baseline's are grey; a subject's pass, fail as
// recorded (accepted), fail unexpectedly, or pass where a failure was recorded.
std::string outcomeClass(const std::string& role, const std::string& status,
                         const std::string& expected) {
  if (role == "baseline") return "baseline";
  if (status == "pass") return expected == "pass" ? "pass" : "surprise";
  return expected == "fail" ? "accepted" : "fail";
}

std::string propertyRows(const Field& root) {
  std::string rows;
  for (const Field& p : root["properties"].items()) {
    const std::string role = p["role"].str(), status = p["status"].str(),
                      expected = p["expected"].str();
    rows += fmt::format(
        "<tr "
        "class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</"
        "td><td>{}</td><td>{}</td></tr>\n",
        outcomeClass(role, status, expected), escapeHtml(p["scenario"].str()), escapeHtml(role),
        escapeHtml(p["id"].str()), escapeHtml(status), escapeHtml(expected),
        number(p["value"].numOrNull()), number(p["limit"].numOrNull()),
        escapeHtml(p["detail"].str()), escapeHtml(p["why"].str()));
  }
  return rows;
}

// verification.json's properties of one scenario, by id.
using PropertiesOf = std::map<std::string, std::map<std::string, Field>>;

PropertiesOf propertiesByScenario(const Field& root, std::vector<std::string>& ids) {
  PropertiesOf out;
  for (const Field& p : root["properties"].items()) {
    const std::string id = p["id"].str();
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    out[p["scenario"].str()].emplace(id, p);
  }
  return out;
}

// A requirement's cell on the first screen: its outcome, marked when the failure is recorded.
std::string requirementCell(const Field* p, const std::string& text) {
  if (!p) return "<td>—</td>";
  const std::string status = (*p)["status"].str(), expected = (*p)["expected"].str();
  const std::string cls = outcomeClass("subject", status, expected);
  const std::string mark = cls == "accepted" ? " (recorded: accepted deviation)"
                           : cls == "fail"   ? " (not as recorded)"
                                             : "";
  return fmt::format("<td class=\"{}\"><b>{}</b>{}{}</td>", cls,
                     status == "pass" ? "held" : "violated", escapeHtml(mark),
                     text.empty() ? "" : "<br>" + escapeHtml(text));
}

// The first screen: per subject scenario, whether each requirement held, with the energy
// limit's numbers; then the accepted deviations with their reasons; then the regression verdict.
std::string verdictsSection(const Field& root) {
  std::vector<std::string> ids;
  const PropertiesOf by = propertiesByScenario(root, ids);
  const bool contacts = std::find(ids.begin(), ids.end(), "contact_energy") != ids.end();
  auto find = [&](const std::string& scenario, const std::string& id) -> const Field* {
    const auto s = by.find(scenario);
    if (s == by.end()) return nullptr;
    const auto p = s->second.find(id);
    return p == s->second.end() ? nullptr : &p->second;
  };
  const std::string requirements = root["requirements_verdict"].str();
  std::string html = fmt::format(
      "<section class=\"verdicts\">\n<p class=\"banner {0}\">Requirements: <b>{1}</b></p>\n"
      "<p>Separately, the regression verdict (every property as the campaign records it): "
      "<b>{4}</b>, below after "
      "the accepted deviations.</p>\n"
      "<p>The requirements are the energy limit (L = T + U never above L_lim) and the stability "
      "condition "
      "(the proportional gain never rises faster than the Lyapunov condition allows){2}, on every "
      "subject scenario. "
      "Convergence (back into the settle band) is shown beside them. Baselines are run for "
      "comparison and do not count.</p>\n"
      "<h2>Requirements per subject scenario</h2>\n<table "
      "class=\"requirements\"><tr><th>scenario</th>"
      "<th>energy limit: peak L against L_lim</th><th>margin (+) or excess (−), J</th><th>time "
      "over L_lim</th>"
      "<th>stability condition</th>{3}<th>convergence</th></tr>\n",
      requirements == "held" ? "held" : "violated", escapeHtml(requirements),
      contacts
          ? ", and the contact energy (½ μ v² at each contact point within its body region's limit)"
          : "",
      contacts ? "<th>contact energy</th>" : "", escapeHtml(root["verdict"].str()));
  for (const Field& sc : root["scenarios"].items()) {
    if (sc["role"].str() != "subject") continue;
    const std::string name = sc["name"].str();
    const Field summary = sc["summary"];
    std::string row = fmt::format("<tr><td>{}</td>", escapeHtml(name));
    if (const Field* e = find(name, "energy_bound")) {
      const std::optional<double> peak = (*e)["value"].numOrNull(),
                                  limit = (*e)["limit"].numOrNull();
      const double over = summary["time_over_limit_s"].num();
      const std::string compare = peak && limit ? fmt::format("{:.4g} J {} {:.4g} J", *peak,
                                                              *peak <= *limit ? "≤" : ">", *limit)
                                                : "—";
      row += requirementCell(e, compare);
      row += peak && limit ? fmt::format("<td class=\"num\">{:+.4f}</td>", *limit - *peak)
                           : "<td>—</td>";
      row += fmt::format("<td class=\"num\">{:.3f} s</td>", over);
    } else {
      row += "<td>—</td><td>—</td><td>—</td>";
    }
    row += requirementCell(find(name, "stability_condition"), "");
    if (contacts) {  // a scenario without contact points has nothing to hold: say so, not "held"
      const Field* c = find(name, "contact_energy");
      row += c && (*c)["detail"].str() == "no contacts in the scenario"
                 ? "<td>none (no contact points)</td>"
                 : requirementCell(c, "");
    }
    const std::optional<double> settle = summary["settle_time_s"].numOrNull();
    row += requirementCell(
        find(name, "convergence"),
        settle ? fmt::format("settles {:.2f} s after the last push", *settle) : "does not settle");
    html += row + "</tr>\n";
  }
  html += "</table>\n";

  // The deviations the campaign accepts: subject properties that fail as recorded, with why.
  std::string accepted;
  std::size_t total = 0, as_recorded = 0;
  std::string surprises;
  for (const Field& p : root["properties"].items()) {
    if (p["role"].str() != "subject") continue;
    ++total;
    const std::string status = p["status"].str(), expected = p["expected"].str();
    if (status == expected)
      ++as_recorded;
    else
      surprises +=
          fmt::format("<li>{} <code>{}</code> is {} where {} is recorded{}</li>\n",
                      escapeHtml(p["scenario"].str()), escapeHtml(p["id"].str()),
                      escapeHtml(status), escapeHtml(expected),
                      p["why"].str().empty() ? "" : " (" + escapeHtml(p["why"].str()) + ")");
    if (status == "fail" && expected == "fail")
      accepted +=
          fmt::format("<tr class=\"accepted\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                      escapeHtml(p["scenario"].str()), escapeHtml(p["id"].str()),
                      escapeHtml(p["detail"].str()), escapeHtml(p["why"].str()));
  }
  html += "<h2>Accepted deviations</h2>\n";
  html +=
      accepted.empty()
          ? "<p>None: no property of a subject scenario is recorded as failing.</p>\n"
          : "<p>Properties of subject scenarios that fail and that the campaign records as "
            "failing, each with the "
            "reason recorded beside it (<code>expect: {property: {status: fail, why: "
            "...}}</code>). Accepted here "
            "means known and explained, not safe: the requirements verdict above counts them.</p>\n"
            "<table "
            "class=\"deviations\"><tr><th>scenario</th><th>property</th><th>evidence</th><th>why "
            "(recorded)</th></tr>\n" +
                accepted + "</table>\n";
  const std::string verdict = root["verdict"].str();
  html += fmt::format(
      "<h2>Regression verdict: <span class=\"{}\">{}</span></h2>\n<p>{} of {} properties of "
      "subject scenarios came "
      "out as the campaign records them (<code>expect</code>; pass where it is silent). This "
      "verdict says whether "
      "anything changed since the outcomes were recorded; it is not the requirements "
      "verdict.</p>\n{}",
      verdict == "pass" ? "pass" : "fail", escapeHtml(verdict), as_recorded, total,
      surprises.empty() ? "" : "<p>Not as recorded:</p><ul>\n" + surprises + "</ul>\n");

  // The scenario × property matrix.
  html +=
      "<h2>Scenario × property</h2>\n<table class=\"matrix\"><tr><th>scenario</th><th>role</th>";
  for (const auto& id : ids) html += "<th>" + escapeHtmlBreakable(id) + "</th>";
  html += "</tr>\n";
  for (const Field& sc : root["scenarios"].items()) {
    const std::string name = sc["name"].str(), role = sc["role"].str();
    html += fmt::format("<tr><td>{}</td><td>{}</td>", escapeHtml(name), escapeHtml(role));
    for (const auto& id : ids) {
      const Field* p = find(name, id);
      if (!p) {
        html += "<td>—</td>";
        continue;
      }
      const std::string status = (*p)["status"].str(),
                        cls = outcomeClass(role, status, (*p)["expected"].str());
      html += fmt::format("<td class=\"{}\">{}{}</td>", cls, escapeHtml(status),
                          cls == "accepted" ? "*" : "");
    }
    html += "</tr>\n";
  }
  html +=
      "</table>\n<p class=\"legend\"><span class=\"pass\">pass</span> <span class=\"fail\">fail, "
      "not as recorded</span> "
      "<span class=\"accepted\">fail* as recorded (accepted deviation)</span> <span "
      "class=\"surprise\">pass where a "
      "failure is recorded</span> <span class=\"baseline\">baseline (does not "
      "count)</span></p>\n</section>\n";
  return html;
}

std::string findingsSection(const Field& root) {
  const std::vector<Field> findings = root["findings"].items();
  if (findings.empty()) return "";
  std::string html =
      "<h2>What the law does here (computed findings)</h2>\n"
      "<table><tr><th>finding</th><th>scenario</th><th>value</th><th>what it means</th></tr>\n";
  for (const Field& f : findings) {
    const std::optional<double> value = f["value"].numOrNull();
    const std::string unit = f["unit"].str();
    html += fmt::format("<tr><td>{} <code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                        escapeHtml(f["title"].str()), escapeHtml(f["id"].str()),
                        escapeHtml(f["scenario"].str()),
                        value ? escapeHtml(number(value) + (unit.empty() ? "" : " " + unit)) : "—",
                        escapeHtml(f["text"].str()));
  }
  return html + "</table>\n";
}

std::string claimsSection(const Field& root) {
  const std::vector<Field> claims = root["claims"].items();
  if (claims.empty()) return "";
  std::string html =
      "<h2>The thesis's claims beside ecpd's</h2>\n"
      "<table><tr><th>claim</th><th>scenario</th><th>quantity</th><th>condition</th><th>thesis</th>"
      "<th>ecpd</th><th>here</th><th>why</th></tr>\n";
  for (const Field& c : claims) {
    const bool holds = c["holds"].boolean();
    html += fmt::format(
        "<tr "
        "class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</"
        "td><td>{}</td></tr>\n",
        holds ? "claim-holds" : "claim-fails", escapeHtml(c["claim"].str()),
        escapeHtml(c["scenario"].str()), escapeHtml(c["quantity"].str()),
        escapeHtml(c["condition"].str()), number(c["thesis"].numOrNull()),
        number(c["ecpd"].numOrNull()), holds ? "holds" : "does not hold here",
        escapeHtml(c["why"].str()));
  }
  return html + "</table>\n";
}

std::string provenanceSection(const Field& root) {
  const Field provenance = root["provenance"];
  std::string html = fmt::format(
      "<h2>Provenance</h2>\n<p>ecpd {} ({}), run {}. The inputs and their SHA-256:</p>\n"
      "<table><tr><th>input file</th><th>SHA-256</th></tr>\n",
      escapeHtml(root["ecpd_version"].str()), escapeHtml(root["git_revision"].str()),
      escapeHtml(provenance["date"].str()));
  for (const Field& f : provenance["inputs"].items())
    html += fmt::format("<tr><td>{}</td><td><code>{}</code></td></tr>\n",
                        escapeHtml(f["file"].str()), escapeHtml(f["sha256"].str()));
  html +=
      "</table>\n<p>The integrator and the controller of each scenario:</p>\n"
      "<table><tr><th>scenario</th><th>integrator</th><th>rtol</th><th>atol</th><th>rate (Hz)</th>"
      "<th>controller</th><th>K_p0</th><th>K_d0</th><th>K_dmax</th><th>L_lim "
      "(J)</th><th>α</th><th>β</th>"
      "<th>stability</th><th>η</th><th>gain rise (per tick)</th><th>energy feedback</th><th>torque "
      "limits</th></tr>\n";
  for (const Field& s : root["scenarios"].items()) {
    const Field i = s["integrator"], c = s["controller"];
    const double rate = c["rate_hz"].num();
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{:g}</td><td>{:g}</td><td>{}</td><td>{}</td><td>{}</"
        "td><td>{}</td>"
        "<td>{}</td><td>{:g}</td><td>{:g}</td><td>{:g}</td><td>{}</td><td>{:g}</td><td>{:g}</"
        "td><td>{}</td><td>{}</td></tr>\n",
        escapeHtml(s["name"].str()), escapeHtml(i["method"].str()), i["rtol"].num(),
        i["atol"].num(), rate > 0 ? fmt::format("{:g}", rate) : "continuous",
        escapeHtml(c["type"].str()), gains(c["kp0"]), gains(c["kd0"]), gains(c["kd_max"]),
        c["energy_limit"].num(), c["alpha"].num(), c["beta"].num(),
        escapeHtml(c["stability"].str()), c["eta"].num(), c["gain_rise_rate"].num(),
        escapeHtml(c["energy_feedback"].str()), escapeHtml(c["torque_limits"].str()));
  }
  return html + "</table>\n";
}

// One scenario's figures, read from its folder: the panels' data, ready to draw.
struct ScenarioFigures {
  std::string name, source, joint;
  std::vector<Panel> panels;  // empty: the run has no trace
};

ScenarioFigures loadFigures(const std::string& dir, const Field& entry) {
  ScenarioFigures fig;
  fig.name = entry["name"].str();
  fig.source = entry["file"].str();
  fig.joint = entry["figure_joint"].str();
  std::vector<std::pair<double, double>> pushes;
  for (const Field& d : entry["disturbance_intervals_s"].items()) {
    const std::vector<Field> ends = d.items();
    if (ends.size() != 2) d.fail("[start, end] in s");
    pushes.emplace_back(ends[0].num(), ends[1].num());
  }
  const std::string folder = dir + "/" + fig.name;
  if (!std::filesystem::is_directory(folder))
    throw InputError(
        fmt::format("{}: no such folder (expected the scenario's trace.csv, budget.csv and "
                    "summary.json, as verification.json lists it)",
                    folder));
  const std::string summary_file = folder + "/summary.json";
  const json summary = readJson(summary_file, "the scenario's summary.json written by ecpd");
  const Field s(&summary, "", summary_file);
  if (s["scenario"].str() != fig.name)
    throw InputError(fmt::format(
        "{}: scenario: '{}', expected '{}' (the scenario verification.json lists for this folder)",
        summary_file, s["scenario"].str(), fig.name));
  const double limit = s["energy_limit_J"].num();
  const NumericCsv trace = readNumericCsv(folder + "/trace.csv");
  const NumericCsv budget = readNumericCsv(folder + "/budget.csv");
  const std::size_t n = trace.rows();
  if (budget.rows() != n)
    throw InputError(fmt::format("{}: {} rows, expected {} (one per row of trace.csv)", budget.path,
                                 budget.rows(), n));
  if (n == 0) return fig;

  // Every row: plotSvgs decimates each series for drawing (plots.h, drawnSamples).
  auto series = [&](const std::string& title, const std::vector<double>& column) {
    return Series{title, column, "lines"};
  };
  auto constant = [&](const std::string& title, double value) {
    return Series{title, std::vector<double>(n, value), "lines"};
  };
  const std::vector<double>& t = trace.column("t");
  const std::string& j = fig.joint;
  fig.panels.push_back({"Energies",
                        "t (s)",
                        "J",
                        t,
                        {series("T (kinetic)", trace.column("T")),
                         series("U (controller potential)", trace.column("U")),
                         series("L = T + U", trace.column("L")), constant("L_lim", limit)},
                        pushes});
  fig.panels.push_back(
      {"Gains of " + j,
       "t (s)",
       "N·m/rad, N·m·s/rad",
       t,
       {series("K_p", trace.column("kp_" + j)), series("K_d", trace.column("kd_" + j))},
       pushes});
  fig.panels.push_back(
      {"Position of " + j,
       "t (s)",
       "rad",
       t,
       {series("q", trace.column("q_" + j)), series("q_ref", trace.column("qref_" + j))},
       pushes});
  fig.panels.push_back({"Torque of " + j,
                        "t (s)",
                        "N·m",
                        t,
                        {series("τ commanded (the law)", budget.column("tau_cmd_" + j)),
                         series("τ applied (effort limits)", trace.column("tau_" + j))},
                        pushes});
  // The power budget, integrated from the start: which assumption of the proof moves V. Each
  // term integrates over the tick that starts at its row, so the sum at a row counts the
  // ticks before it; a gain change happens at its row, so it counts.
  Panel integrated{"Power budget of V, integrated", "t (s)", "J", t, {}, pushes};
  // The running sum of a per-row column at each row: `at_row` counts the row's own value (a
  // jump at the tick), otherwise only the ticks before it (a flow over the tick it starts).
  auto runningSum = [&](const std::string& title, const std::vector<double>& column, bool at_row) {
    Series out{title, std::vector<double>(n), "lines"};
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (at_row) sum += column[i];
      out.y[i] = sum;
      if (!at_row) sum += column[i];
    }
    return out;
  };
  for (int b = 0; b < simulation::kBudgetTerms; ++b)
    integrated.series.push_back(runningSum(simulation::budgetTermName(b),
                                           budget.column(simulation::budgetTermName(b)), false));
  integrated.series.push_back(runningSum("gain changes", budget.column("dV_gain"), true));
  // Reference steps inside a tick move V by themselves (q_e jumps); shown where there are any.
  const std::vector<double>& jump = budget.column("dV_reference");
  if (std::any_of(jump.begin(), jump.end(), [](double v) { return v != 0.0; }))
    integrated.series.push_back(runningSum("reference steps", jump, false));
  fig.panels.push_back(std::move(integrated));
  fig.panels.push_back({"Lyapunov function V (eq. 4.7)",
                        "t (s)",
                        "J",
                        t,
                        {series("V", trace.column("V")), constant("L_lim", limit)},
                        pushes});
  // Scenarios with contacts: ISO/TS 15066's transferred energy against each region's limit.
  if (summary.contains("contacts")) {
    const NumericCsv contacts = readNumericCsv(folder + "/contact_energy.csv");
    if (contacts.rows() != n)
      throw InputError(fmt::format("{}: {} rows, expected {} (one per row of trace.csv)",
                                   contacts.path, contacts.rows(), n));
    Panel panel{
        "Contact energy ½μv² / L_max (ISO/TS 15066)", "t (s)", "ratio (≤ 1 passes)", t, {}, pushes};
    const std::vector<Field> list = s["contacts"].items();
    for (std::size_t c = 0; c < list.size(); ++c)
      panel.series.push_back(
          series(fmt::format("contact {}: {}, {}", c, list[c]["body_region"].str(),
                             list[c]["contact"].str()),
                 contacts.column(fmt::format("ratio_{}", c))));
    panel.series.push_back(constant("limit", 1.0));
    fig.panels.push_back(std::move(panel));
  }
  return fig;
}

// Each scenario's panels as SVG: every panel of the page in order (moved out of `figures`),
// drawn by up to `threads` gnuplot processes at once (plotSvgs), then dealt back to its
// scenario. No SVG depends on the number of threads.
std::vector<std::vector<std::string>> drawAll(std::vector<ScenarioFigures>& figures,
                                              unsigned threads) {
  std::vector<Panel> all;
  std::vector<std::size_t> count;
  for (ScenarioFigures& f : figures) {
    count.push_back(f.panels.size());
    std::move(f.panels.begin(), f.panels.end(), std::back_inserter(all));
    f.panels.clear();
  }
  std::vector<std::string> drawn = plotSvgs(all, threads);
  std::vector<std::vector<std::string>> svg(figures.size());
  auto next = drawn.begin();
  for (std::size_t k = 0; k < figures.size(); ++k) {
    const auto end = next + static_cast<std::ptrdiff_t>(count[k]);
    svg[k].assign(std::make_move_iterator(next), std::make_move_iterator(end));
    next = end;
  }
  return svg;
}

}  // namespace

std::string verdictHtml(const json& v, const std::string& panels, const std::string& source) {
  const Field root(&v, "", source);
  return fmt::format(R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>ecpd verification: {campaign}</title>
<style>{style}</style></head>
<body><h1>ecpd verification: {campaign}</h1>
{verdicts}
<section class="evidence"><h2>Evidence: every property of every scenario</h2>
<p>ecpd {version} ({revision}). Value and limit in the property's units (CONTRACT.md); the evidence in words.</p>
<table><tr><th>scenario</th><th>role</th><th>property</th><th>status</th><th>expected</th><th>value</th><th>limit</th><th>evidence</th><th>why (recorded)</th></tr>
{rows}</table></section>
{findings}{claims}{provenance}{panels}</body></html>
)",
                     fmt::arg("campaign", escapeHtml(root["campaign"].str())),
                     fmt::arg("style", kReportStyle), fmt::arg("verdicts", verdictsSection(root)),
                     fmt::arg("version", escapeHtml(root["ecpd_version"].str())),
                     fmt::arg("revision", escapeHtml(root["git_revision"].str())),
                     fmt::arg("rows", propertyRows(root)),
                     fmt::arg("findings", findingsSection(root)),
                     fmt::arg("claims", claimsSection(root)),
                     fmt::arg("provenance", provenanceSection(root)), fmt::arg("panels", panels));
}

std::string reportFromDirectory(const std::string& dir, unsigned threads) {
  const std::string file = dir + "/verification.json";
  const json v = readJson(file, "the verification.json written by ecpd verify");
  // Read and check everything before drawing anything: the page itself, then each scenario's files.
  verdictHtml(v, "", file);
  const Field root(&v, "", file);
  // Each scenario's files read and checked on its own thread, into its slot; the first
  // error in the list's order is the one reported, whatever the threads.
  const std::vector<Field> entries = root["scenarios"].items();
  std::vector<ScenarioFigures> figures(entries.size());
  parallelFor(entries.size(), threads,
              [&](std::size_t k) { figures[k] = loadFigures(dir, entries[k]); });
  const std::vector<std::vector<std::string>> svg = drawAll(figures, threads);
  std::string panels;
  for (std::size_t k = 0; k < figures.size(); ++k) {
    const ScenarioFigures& f = figures[k];
    if (svg[k].empty()) {
      panels += "<p>(no trace)</p>";
      continue;
    }
    const std::string folder = escapeHtml(urlSegment(f.name));
    panels += fmt::format(
        "<section class=\"scenario\"><h2 id=\"{0}\">{0}</h2><p>{1}; figures for {2}; pushes "
        "shaded. Drawn at the "
        "panels' pixel columns ({3}); every sample in <a href=\"{4}/trace.csv\">trace.csv</a> and "
        "<a href=\"{4}/budget.csv\">budget.csv</a>, the run's numbers in <a "
        "href=\"{4}/summary.json\">summary.json</a>.</p>\n"
        "<div class=\"panels\">",
        escapeHtml(f.name), escapeHtml(f.source), escapeHtml(f.joint), kDecimationNote, folder);
    for (const std::string& one : svg[k]) panels += "<div class=\"panel\">" + one + "</div>\n";
    panels += "</div></section>\n";
  }
  return verdictHtml(v, panels, file);
}

void writeReportFromDirectory(const std::string& dir, unsigned threads) {
  requireWritableDirectory(dir);
  const std::string html = reportFromDirectory(dir, threads);
  writeFileAtomically(dir + "/report.html", html);
}

}  // namespace ecpd::reports
