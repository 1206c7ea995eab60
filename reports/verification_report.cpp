#include "reports/verification_report.h"

#include "reports/html.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "common/errors.h"
#include "reports/atomic_file.h"
#include "reports/numeric_csv.h"
#include "reports/plots.h"
#include "simulation/closed_loop.h"
#include "common/parallel.h"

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
    return Field(it == value_->end() ? nullptr : &*it, path_.empty() ? key : path_ + "." + key, *file_);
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
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path, ec) || !in)
    throw InputError(fmt::format("{}: cannot open the file (expected {})", path, expected));
  std::stringstream text;
  text << in.rdbuf();
  try {
    return json::parse(text.str());
  } catch (const json::parse_error& e) {
    std::string why = e.what();
    if (const auto at = why.find("] "); why.rfind("[json.exception", 0) == 0 && at != std::string::npos)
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

std::string propertyRows(const Field& root) {
  std::string rows;
  for (const Field& p : root["properties"].items()) {
    const std::string role = p["role"].str(), status = p["status"].str(), expected = p["expected"].str();
    rows += fmt::format(
        "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        role == "baseline" ? "baseline" : (status == expected ? "ok" : "bad"), escapeHtml(p["scenario"].str()),
        escapeHtml(role), escapeHtml(p["id"].str()), escapeHtml(status), escapeHtml(expected), number(p["value"].numOrNull()),
        number(p["limit"].numOrNull()), escapeHtml(p["detail"].str()));
  }
  return rows;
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
                        escapeHtml(f["title"].str()), escapeHtml(f["id"].str()), escapeHtml(f["scenario"].str()),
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
        "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        holds ? "claim-holds" : "claim-fails", escapeHtml(c["claim"].str()), escapeHtml(c["scenario"].str()),
        escapeHtml(c["quantity"].str()), escapeHtml(c["condition"].str()), number(c["thesis"].numOrNull()),
        number(c["ecpd"].numOrNull()), holds ? "holds" : "does not hold here", escapeHtml(c["why"].str()));
  }
  return html + "</table>\n";
}

std::string provenanceSection(const Field& root) {
  const Field provenance = root["provenance"];
  std::string html = fmt::format(
      "<h2>Provenance</h2>\n<p>ecpd {} ({}), run {}. The inputs and their SHA-256:</p>\n"
      "<table><tr><th>input file</th><th>SHA-256</th></tr>\n",
      escapeHtml(root["ecpd_version"].str()), escapeHtml(root["git_revision"].str()), escapeHtml(provenance["date"].str()));
  for (const Field& f : provenance["inputs"].items())
    html += fmt::format("<tr><td>{}</td><td><code>{}</code></td></tr>\n", escapeHtml(f["file"].str()),
                        escapeHtml(f["sha256"].str()));
  html +=
      "</table>\n<p>The integrator and the controller of each scenario:</p>\n"
      "<table><tr><th>scenario</th><th>integrator</th><th>rtol</th><th>atol</th><th>rate (Hz)</th>"
      "<th>controller</th><th>K_p0</th><th>K_d0</th><th>K_dmax</th><th>L_lim (J)</th><th>α</th><th>β</th>"
      "<th>stability</th><th>η</th><th>gain rise (per tick)</th><th>energy feedback</th><th>torque limits</th></tr>\n";
  for (const Field& s : root["scenarios"].items()) {
    const Field i = s["integrator"], c = s["controller"];
    const double rate = c["rate_hz"].num();
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{:g}</td><td>{:g}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{}</td><td>{:g}</td><td>{:g}</td><td>{:g}</td><td>{}</td><td>{:g}</td><td>{:g}</td><td>{}</td><td>{}</td></tr>\n",
        escapeHtml(s["name"].str()), escapeHtml(i["method"].str()), i["rtol"].num(), i["atol"].num(),
        rate > 0 ? fmt::format("{:g}", rate) : "continuous", escapeHtml(c["type"].str()), gains(c["kp0"]),
        gains(c["kd0"]), gains(c["kd_max"]), c["energy_limit"].num(), c["alpha"].num(), c["beta"].num(),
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
    throw InputError(fmt::format("{}: no such folder (expected the scenario's trace.csv, budget.csv and "
                                 "summary.json, as verification.json lists it)", folder));
  const std::string summary_file = folder + "/summary.json";
  const json summary = readJson(summary_file, "the scenario's summary.json written by ecpd");
  const Field s(&summary, "", summary_file);
  if (s["scenario"].str() != fig.name)
    throw InputError(fmt::format("{}: scenario: '{}', expected '{}' (the scenario verification.json lists for this folder)",
                                 summary_file, s["scenario"].str(), fig.name));
  const double limit = s["energy_limit_J"].num();
  const NumericCsv trace = readNumericCsv(folder + "/trace.csv");
  const NumericCsv budget = readNumericCsv(folder + "/budget.csv");
  const std::size_t n = trace.rows();
  if (budget.rows() != n)
    throw InputError(fmt::format("{}: {} rows, expected {} (one per row of trace.csv)", budget.path, budget.rows(), n));
  if (n == 0) return fig;

  // The same sampling and series as the runs in memory drew: about 800 points per panel.
  const std::size_t stride = std::max<std::size_t>(1, n / 800);
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < n; i += stride) rows.push_back(i);
  auto series = [&](const std::string& title, const std::vector<double>& column) {
    Series out{title, {}, "lines"};
    for (std::size_t i : rows) out.y.push_back(column[i]);
    return out;
  };
  auto constant = [&](const std::string& title, double value) {
    return Series{title, std::vector<double>(rows.size(), value), "lines"};
  };
  const std::vector<double> t = series("t", trace.column("t")).y;
  const std::string& j = fig.joint;
  fig.panels.push_back({"Energies", "t (s)", "J", t,
                        {series("T (kinetic)", trace.column("T")),
                         series("U (controller potential)", trace.column("U")),
                         series("L = T + U", trace.column("L")), constant("L_lim", limit)},
                        pushes});
  fig.panels.push_back({"Gains of " + j, "t (s)", "N·m/rad, N·m·s/rad", t,
                        {series("K_p", trace.column("kp_" + j)), series("K_d", trace.column("kd_" + j))},
                        pushes});
  fig.panels.push_back({"Position of " + j, "t (s)", "rad", t,
                        {series("q", trace.column("q_" + j)), series("q_ref", trace.column("qref_" + j))},
                        pushes});
  fig.panels.push_back({"Torque of " + j, "t (s)", "N·m", t,
                        {series("τ commanded (the law)", budget.column("tau_cmd_" + j)),
                         series("τ applied (effort limits)", trace.column("tau_" + j))},
                        pushes});
  // The power budget, integrated from the start: which assumption of the proof moves V. Each
  // term integrates over the tick that starts at its row, so the sum at a row counts the
  // ticks before it; a gain change happens at its row, so it counts.
  Panel integrated{"Power budget of V, integrated", "t (s)", "J", t, {}, pushes};
  // The running sum of a per-row column at the drawn rows: `at_row` counts the row's own value
  // (a jump at the tick), otherwise only the ticks before it (a flow over the tick it starts).
  auto runningSum = [&](const std::string& title, const std::vector<double>& column, bool at_row) {
    Series out{title, {}, "lines"};
    double sum = 0.0;
    for (std::size_t i = 0, next = 0; i < n && next < rows.size(); ++i) {
      if (at_row) sum += column[i];
      if (i == rows[next]) {
        out.y.push_back(sum);
        ++next;
      }
      if (!at_row) sum += column[i];
    }
    return out;
  };
  for (int b = 0; b < simulation::kBudgetTerms; ++b)
    integrated.series.push_back(runningSum(simulation::budgetTermName(b), budget.column(simulation::budgetTermName(b)), false));
  integrated.series.push_back(runningSum("gain changes", budget.column("dV_gain"), true));
  // Reference steps inside a tick move V by themselves (q_e jumps); shown where there are any.
  const std::vector<double>& jump = budget.column("dV_reference");
  if (std::any_of(jump.begin(), jump.end(), [](double v) { return v != 0.0; }))
    integrated.series.push_back(runningSum("reference steps", jump, false));
  fig.panels.push_back(std::move(integrated));
  fig.panels.push_back({"Lyapunov function V (eq. 4.7)", "t (s)", "J", t,
                        {series("V", trace.column("V")), constant("L_lim", limit)}, pushes});
  // Scenarios with contacts: ISO/TS 15066's transferred energy against each region's limit.
  if (summary.contains("contacts")) {
    const NumericCsv contacts = readNumericCsv(folder + "/contact_energy.csv");
    if (contacts.rows() != n)
      throw InputError(fmt::format("{}: {} rows, expected {} (one per row of trace.csv)", contacts.path,
                                   contacts.rows(), n));
    Panel panel{"Contact energy ½μv² / L_max (ISO/TS 15066)", "t (s)", "ratio (≤ 1 passes)", t, {}, pushes};
    const std::vector<Field> list = s["contacts"].items();
    for (std::size_t c = 0; c < list.size(); ++c)
      panel.series.push_back(series(fmt::format("contact {}: {}, {}", c, list[c]["body_region"].str(),
                                                list[c]["contact"].str()),
                                    contacts.column(fmt::format("ratio_{}", c))));
    panel.series.push_back(constant("limit", 1.0));
    fig.panels.push_back(std::move(panel));
  }
  return fig;
}

// Each scenario's panels as SVG, one gnuplot process per scenario, the scenarios spread over
// up to `threads` threads; results in their scenario's slot, so the order never depends on
// timing. The first failure in scenario order is rethrown.
std::vector<std::vector<std::string>> drawAll(const std::vector<ScenarioFigures>& figures, unsigned threads) {
  std::vector<std::vector<std::string>> svg(figures.size());
  parallelFor(figures.size(), threads, [&](std::size_t k) { svg[k] = plotSvgs(figures[k].panels); });
  return svg;
}

}  // namespace

std::string verdictHtml(const json& v, const std::string& panels, const std::string& source) {
  const Field root(&v, "", source);
  return fmt::format(R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>ecpd verification: {campaign}</title>
<style>body{{font-family:sans-serif;margin:2em}} table{{border-collapse:collapse}}
td,th{{border:1px solid #999;padding:3px 6px;font-size:13px;vertical-align:top}}
tr.bad td{{background:#fdd}} tr.ok td{{background:#efe}} tr.baseline td{{color:#555}}
tr.claim-holds td{{background:#efe}} tr.claim-fails td{{background:#fed}}
.panels{{display:flex;flex-wrap:wrap}} .panel{{margin:4px}}</style></head>
<body><h1>ecpd verification: {campaign}</h1>
<p>Verdict: <b>{verdict}</b> (every property of every subject scenario as its <code>expect</code> says).
ecpd {version} ({revision}). Baselines are shown for comparison and do not count.</p>
<table><tr><th>scenario</th><th>role</th><th>property</th><th>status</th><th>expected</th><th>value</th><th>limit</th><th>evidence</th></tr>
{rows}</table>
{findings}{claims}{provenance}{panels}</body></html>
)",
                     fmt::arg("campaign", escapeHtml(root["campaign"].str())),
                     fmt::arg("verdict", escapeHtml(root["verdict"].str())),
                     fmt::arg("version", escapeHtml(root["ecpd_version"].str())),
                     fmt::arg("revision", escapeHtml(root["git_revision"].str())),
                     fmt::arg("rows", propertyRows(root)), fmt::arg("findings", findingsSection(root)),
                     fmt::arg("claims", claimsSection(root)), fmt::arg("provenance", provenanceSection(root)),
                     fmt::arg("panels", panels));
}

std::string reportFromDirectory(const std::string& dir, unsigned threads) {
  const std::string file = dir + "/verification.json";
  const json v = readJson(file, "the verification.json written by ecpd verify");
  // Read and check everything before drawing anything: the page itself, then each scenario's files.
  verdictHtml(v, "", file);
  const Field root(&v, "", file);
  std::vector<ScenarioFigures> figures;
  for (const Field& entry : root["scenarios"].items()) figures.push_back(loadFigures(dir, entry));
  const std::vector<std::vector<std::string>> svg = drawAll(figures, threads);
  std::string panels;
  for (std::size_t k = 0; k < figures.size(); ++k) {
    const ScenarioFigures& f = figures[k];
    if (f.panels.empty()) {
      panels += "<p>(no trace)</p>";
      continue;
    }
    panels += fmt::format("<h2 id=\"{0}\">{0}</h2><p>{1}; figures for {2}; pushes shaded.</p>\n<div class=\"panels\">",
                          escapeHtml(f.name), escapeHtml(f.source), escapeHtml(f.joint));
    for (std::size_t i = 0; i < f.panels.size(); ++i) panels += "<div class=\"panel\">" + svg[k][i] + "</div>\n";
    panels += "</div>\n";
  }
  return verdictHtml(v, panels, file);
}

void writeReportFromDirectory(const std::string& dir, unsigned threads) {
  requireWritableDirectory(dir);
  const std::string html = reportFromDirectory(dir, threads);
  writeFileAtomically(dir + "/report.html", html);
}

}  // namespace ecpd::reports
