#include "reports/plots.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/cleanup.h"
#include "common/parallel.h"

namespace ecpd::reports {
namespace {

// A gnuplot string literal that stays data whatever the text holds. Gnuplot expands backquotes
// (shell commands) and backslash escapes inside double quotes, never inside single quotes, where
// the only special character is the quote itself, written twice. A control character would end
// the command line and start a new one, so it becomes a space.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The range a panel's axis spans: the finite values' extent, padded by 4 % (a flat series gets
// a unit band), so that pixel positions are known before gnuplot draws.
std::pair<double, double> axisRange(double lo, double hi) {
  if (!(lo <= hi)) return {0.0, 1.0};  // nothing finite
  const double pad = hi > lo ? 0.04 * (hi - lo) : std::max(1.0, std::abs(lo)) * 0.05;
  return {lo - pad, hi + pad};
}

// A tic step giving about `count` tics over [lo, hi]: 1, 2 or 5 times a power of ten.
double ticStep(double lo, double hi, int count) {
  const double raw = (hi - lo) / count;
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * decade >= raw) return m * decade;
  return 10.0 * decade;
}

// Writes `x y` rows of the drawn samples; a blank line where a non-finite sample breaks the line.
void writeSeries(std::ofstream& out, const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<std::size_t>& drawn) {
  out.precision(9);
  for (std::size_t i : drawn) {
    if (std::isfinite(x[i]) && std::isfinite(y[i]))
      out << x[i] << ' ' << y[i] << '\n';
    else
      out << '\n';
  }
}

// gnuplot's SVG, made lean for inlining (a report holds a hundred panels): empty groups, the
// point-symbol definitions when no symbol is used, the attributes that state SVG's defaults
// (butt caps, miter joins) and the indentation go; the coordinates of paths and polygons keep
// one decimal (0.1 px). What is drawn is unchanged to 0.1 px.
std::string compactSvg(std::string svg) {
  auto replaceAll = [](std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
      s.replace(at, from.size(), to);
  };
  replaceAll(svg, " stroke-linecap=\"butt\" stroke-linejoin=\"miter\"", "");
  // The one font of every text, said once on the canvas (SVG inherits it).
  replaceAll(svg, " font-family=\"sans\" font-size=\"10.00\" ", " ");
  replaceAll(svg, "<g id=\"gnuplot_canvas\">",
             "<g id=\"gnuplot_canvas\" font-family=\"sans\" font-size=\"10.00\">");
  replaceAll(svg, "  ", " ");
  // Paths of a single point (the tic marks of `set tics scale 0`) draw nothing.
  for (std::size_t at = svg.find("<path stroke='black' d='M"); at != std::string::npos;
       at = svg.find("<path stroke='black' d='M", at)) {
    const std::size_t end = svg.find("'/>", at);
    const std::string d = end == std::string::npos ? "" : svg.substr(at + 25, end - at - 25);
    if (!d.empty() && d.find_first_not_of("0123456789., -") == std::string::npos)
      svg.erase(at, end + 3 - at);
    else
      at += 25;
  }
  if (const auto defs = svg.find("<defs>"), end = svg.find("</defs>");
      defs != std::string::npos && end != std::string::npos &&
      svg.find("<use", end) == std::string::npos)
    svg.erase(defs, end + 7 - defs);
  // Lines without their indentation, blank lines dropped.
  std::string out;
  out.reserve(svg.size());
  for (std::size_t at = 0; at < svg.size();) {
    std::size_t end = svg.find('\n', at);
    if (end == std::string::npos) end = svg.size();
    std::size_t start = svg.find_first_not_of(" \t", at);
    if (start < end) out.append(svg, start, end - start).push_back('\n');
    at = end + 1;
  }
  // Empty groups (a group opened and closed with nothing between), until none is left.
  for (bool again = true; again;) {
    again = false;
    std::string kept;
    kept.reserve(out.size());
    for (std::size_t at = 0; at < out.size();) {
      const std::size_t open = out.find("<g ", at);
      if (open == std::string::npos) {
        kept.append(out, at, std::string::npos);
        break;
      }
      const std::size_t close_tag = out.find('>', open);
      const std::size_t next = close_tag == std::string::npos
                                   ? std::string::npos
                                   : out.find_first_not_of(" \t\n", close_tag + 1);
      if (next != std::string::npos && out[close_tag - 1] != '/' &&
          out.compare(next, 4, "</g>") == 0) {
        kept.append(out, at, open - at);
        at = next + 4;
        if (at < out.size() && out[at] == '\n') ++at;
        again = true;
      } else {
        kept.append(out, at, open + 3 - at);
        at = open + 3;
      }
    }
    out.swap(kept);
  }
  // Coordinates in d='...' and points='...' (and only there) to one decimal.
  std::string lean;
  lean.reserve(out.size());
  bool in_coordinates = false;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const char c = out[i];
    if (!in_coordinates) {
      lean.push_back(c);
      auto endsWith = [&](const std::string& tail) {
        return lean.size() >= tail.size() &&
               lean.compare(lean.size() - tail.size(), tail.size(), tail) == 0;
      };
      if (c == '\'' && (endsWith(" d='") || endsWith("points = '") || endsWith("points='")))
        in_coordinates = true;
      continue;
    }
    if (c == '\'') in_coordinates = false;
    // Skip a second decimal: digit '.' digit, then digits.
    if (std::isdigit(static_cast<unsigned char>(c)) && lean.size() >= 2 &&
        lean[lean.size() - 2] == '.' && std::isdigit(static_cast<unsigned char>(lean.back())))
      continue;
    lean.push_back(c);
  }
  return lean;
}

}  // namespace

std::vector<std::size_t> drawnSamples(const std::vector<double>& x, const std::vector<double>& y,
                                      int columns, double height_px, double y_low, double y_high,
                                      double tolerance_px) {
  const std::size_t n = std::min(x.size(), y.size());
  std::vector<std::size_t> m4;
  if (n == 0) return m4;
  const double x0 = x.front(), x1 = x[n - 1];
  const double width = x1 > x0 ? x1 - x0 : 1.0;
  auto columnOf = [&](double xi) {
    const double c = std::floor((xi - x0) / width * columns);
    return static_cast<long>(std::clamp(c, 0.0, static_cast<double>(columns - 1)));
  };
  // M4 per column, over runs of finite samples; a non-finite sample stands alone.
  std::size_t i = 0;
  while (i < n) {
    if (!std::isfinite(y[i]) || !std::isfinite(x[i])) {
      m4.push_back(i++);
      continue;
    }
    const long c = columnOf(x[i]);
    std::size_t first = i, last = i, lo = i, hi = i;
    while (i < n && std::isfinite(y[i]) && std::isfinite(x[i]) && columnOf(x[i]) == c) {
      if (y[i] < y[lo]) lo = i;
      if (y[i] > y[hi]) hi = i;
      last = i++;
    }
    std::size_t four[] = {first, lo, hi, last};
    std::sort(std::begin(four), std::end(four));
    for (std::size_t k : four)
      if (m4.empty() || m4.back() != k) m4.push_back(k);
  }
  // Thinning: from each kept sample (the anchor), extend a straight segment over the following
  // M4 samples while every sample between lies within tolerance_px of it, vertically, in pixels.
  const double px_per_y = y_high > y_low ? height_px / (y_high - y_low) : 0.0;
  const double px_per_x = static_cast<double>(columns) / width;
  auto finite = [&](std::size_t k) { return std::isfinite(x[k]) && std::isfinite(y[k]); };
  std::vector<std::size_t> kept;
  std::size_t a = 0;
  while (a < m4.size()) {
    kept.push_back(m4[a]);
    if (!finite(m4[a])) {
      ++a;
      continue;
    }
    std::size_t e = a + 1;
    // Try to extend the segment a → e + 1; stop at a break or when a sample between leaves the band.
    while (e + 1 < m4.size() && finite(m4[e]) && finite(m4[e + 1])) {
      const std::size_t ia = m4[a], ie = m4[e + 1];
      const double dx = (x[ie] - x[ia]) * px_per_x;
      bool straight = dx > 0.0;
      for (std::size_t k = a + 1; straight && k <= e; ++k) {
        const std::size_t ik = m4[k];
        const double f = (x[ik] - x[ia]) * px_per_x / dx;
        const double on_line = y[ia] + f * (y[ie] - y[ia]);
        straight = std::abs(y[ik] - on_line) * px_per_y <= tolerance_px;
      }
      if (!straight) break;
      ++e;
    }
    a = e;
  }
  return kept;
}

namespace {

// panels[0, count) drawn by one gnuplot process, in order.
std::vector<std::string> drawInOneProcess(const Panel* panels, std::size_t count) {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path();
  removeStaleTemporaries(tmp.string(), "ecpd_plot_");
  std::string pattern = (tmp / (temporaryPrefix("ecpd_plot_") + "XXXXXX")).string();
  if (!::mkdtemp(pattern.data()))
    throw std::runtime_error("cannot make a temporary folder for gnuplot");
  const fs::path dir(pattern);
  registerTemporary(pattern);
  struct Remove {  // on every way out of here, an exception included
    std::string path;
    ~Remove() {
      std::error_code ec;
      fs::remove_all(path, ec);
      unregisterTemporary(path);
    }
  } remove{pattern};
  const int columns = static_cast<int>(std::lround((kPlotRight - kPlotLeft) * kPanelWidthPx));
  const double height_px = (kPlotTop - kPlotBottom) * kPanelHeightPx;
  std::string script;
  for (std::size_t p = 0; p < count; ++p) {
    const Panel& panel = panels[p];
    double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
    for (double v : panel.x)
      if (std::isfinite(v)) x_lo = std::min(x_lo, v), x_hi = std::max(x_hi, v);
    for (const auto& s : panel.series)
      for (double v : s.y)
        if (std::isfinite(v)) y_lo = std::min(y_lo, v), y_hi = std::max(y_hi, v);
    const auto [ylow, yhigh] = axisRange(y_lo, y_hi);
    const auto [xlow, xhigh] = x_lo < x_hi ? std::pair{x_lo, x_hi} : axisRange(x_lo, x_hi);
    script += fmt::format(
        "reset\nset terminal svg size {},{} fixed noenhanced font 'sans,10'\nset output {}\n"
        "set title {}\nset xlabel {}\nset ylabel {}\nset border 3\nset xtics nomirror {:.6g}\nset "
        "ytics nomirror {:.6g}\n"
        "set tics scale 0\nset grid ytics\nset key outside right top\n"
        "set lmargin at screen {}\nset rmargin at screen {}\nset bmargin at screen {}\nset tmargin "
        "at screen {}\n"
        "set xrange [{:.17g}:{:.17g}]\nset yrange [{:.17g}:{:.17g}]\n",
        kPanelWidthPx, kPanelHeightPx, quoted((dir / fmt::format("out{}.svg", p)).string()),
        quoted(panel.title), quoted(panel.xlabel), quoted(panel.ylabel), ticStep(xlow, xhigh, 5),
        ticStep(ylow, yhigh, 5), kPlotLeft, kPlotRight, kPlotBottom, kPlotTop, xlow, xhigh, ylow,
        yhigh);
    int object = 1;
    for (const auto& [a, b] : panel.shaded)
      script += fmt::format(
          "set object {} rect from {},graph 0 to {},graph 1 fc rgb '#dde8ff' fs solid 0.5 noborder "
          "behind\n",
          object++, a, b);
    script += "plot ";
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
      const Series& s = panel.series[k];
      const fs::path data = dir / fmt::format("data{}_{}.txt", p, k);
      std::ofstream out(data);
      writeSeries(out, panel.x, s.y, drawnSamples(panel.x, s.y, columns, height_px, ylow, yhigh));
      script += fmt::format("{}{} using 1:2 with {} lw 1.5 title {}", k ? ", " : "",
                            quoted(data.string()), s.style, quoted(s.title));
    }
    if (panel.series.empty()) script += "NaN notitle";
    script += "\nunset output\n";  // closes the SVG before the next panel
  }
  std::ofstream(dir / "plot.gp") << script;
  const std::string cmd =
      fmt::format("gnuplot {} 2>{}", (dir / "plot.gp").string(), (dir / "err.txt").string());
  const int rc = std::system(cmd.c_str());
  std::vector<std::string> svgs;
  for (std::size_t p = 0; p < count; ++p) svgs.push_back(slurp(dir / fmt::format("out{}.svg", p)));
  const std::string err = slurp(dir / "err.txt");
  for (std::size_t p = 0; p < count; ++p) {
    if (rc != 0 || svgs[p].empty())
      throw std::runtime_error("gnuplot could not draw '" + panels[p].title + "': " + err);
    // Inline in HTML: drop the XML prolog and doctype.
    const auto at = svgs[p].find("<svg");
    if (at != std::string::npos) svgs[p] = compactSvg(svgs[p].substr(at));
  }
  return svgs;
}

}  // namespace

std::string plotSvg(const Panel& panel) { return plotSvgs({panel}).front(); }

std::vector<std::string> plotSvgs(const std::vector<Panel>& panels, unsigned processes) {
  if (panels.empty()) return {};
  if (processes == 0) processes = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t shares = std::min<std::size_t>(processes, panels.size());
  // Share k is the panels [k n / shares, (k + 1) n / shares); each SVG lands in its panel's slot.
  std::vector<std::string> svgs(panels.size());
  parallelFor(shares, static_cast<unsigned>(shares), [&](std::size_t k) {
    const std::size_t begin = k * panels.size() / shares, end = (k + 1) * panels.size() / shares;
    std::vector<std::string> drawn = drawInOneProcess(panels.data() + begin, end - begin);
    std::move(drawn.begin(), drawn.end(), svgs.begin() + static_cast<std::ptrdiff_t>(begin));
  });
  return svgs;
}

}  // namespace ecpd::reports
