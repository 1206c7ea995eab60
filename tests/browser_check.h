#pragma once
// What a person sees of a report: its page rendered by headless Chromium (the boxes the panels
// take, a screenshot kept as a test artefact) and its PDF's first page rendered by pdftoppm.
#include <fmt/format.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <regex>

#include "reports/browser.h"
#include "tests/cli_fixture.h"

namespace ecpd::testing_support {

namespace fs = std::filesystem;

struct Box {
  double width = 0, height = 0;
};

using ecpd::testing::slurp;

// The rows of a report's verdict table (scenario, property, status, expected, value, limit)
// against verification.json's `properties`: each field checked, and how many rows matched.
inline std::size_t verdictRowsMatching(const std::string& html,
                                       const nlohmann::json& verification) {
  const std::regex row(
      "<tr class=\"[a-z]+\"><td>([^<]*)</td><td>[^<]*</td><td>([^<]*)</td><td>([^<]*)</td>"
      "<td>([^<]*)</td><td>([^<]*)</td><td>([^<]*)</td>");
  std::size_t matched = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), row); it != std::sregex_iterator();
       ++it) {
    const auto& m = *it;
    for (const auto& p : verification["properties"])
      if (p["scenario"] == m[1].str() && p["id"] == m[2].str()) {
        EXPECT_EQ(p["status"], m[3].str());
        EXPECT_EQ(p["expected"], m[4].str());
        EXPECT_EQ(fmt::format("{:.6g}", p["value"].get<double>()), m[5].str()) << p["id"];
        EXPECT_EQ(fmt::format("{:.6g}", p["limit"].get<double>()), m[6].str()) << p["id"];
        ++matched;
      }
  }
  return matched;
}

// What a JavaScript expression evaluates to (as a string) on the page rendered `window_width`
// px wide: a copy of the page beside it (so that relative links resolve alike) gets a script
// that writes the value into the DOM, which --dump-dom hands back. Empty, with `error` set,
// when no value came back.
inline std::string renderedValue(const fs::path& html, const std::string& expression,
                                 std::string* error = nullptr, int window_width = 1400) {
  std::string page = slurp(html);
  const std::string script =
      "<script>(function(){var p=document.createElement('pre');p.id='ecpd-probe';"
      "p.textContent='VALUE['+(" +
      expression + ")+']';document.body.appendChild(p);})();</script>";
  const std::size_t end = page.rfind("</body>");
  page.insert(end == std::string::npos ? page.size() : end, script);
  const fs::path copy = html.parent_path() / (".probe-" + html.filename().string());
  std::ofstream(copy, std::ios::binary) << page;
  const reports::BrowserRun run =
      reports::runChromium({fmt::format("--window-size={},3000", window_width), "--dump-dom",
                            reports::fileUrl(copy.string())},
                           120.0, "render " + html.string());
  fs::remove(copy);
  const std::string marker = "id=\"ecpd-probe\">VALUE[";
  const std::size_t at = run.out.find(marker),
                    end_value = at == std::string::npos ? at : run.out.find(']', at);
  if (end_value == std::string::npos) {
    if (error)
      *error = fmt::format("no value in the dumped DOM (exit {}, timed out {}): {}", run.exit_code,
                           run.timed_out, run.err);
    return "";
  }
  return run.out.substr(at + marker.size(), end_value - at - marker.size());
}

// The rendered box of every `.panel svg` of the page, in document order.
inline std::vector<Box> renderedPanelBoxes(const fs::path& html, std::string* error = nullptr,
                                           int window_width = 1400) {
  std::stringstream list(renderedValue(
      html,
      "Array.prototype.map.call(document.querySelectorAll('.panel svg'),function(s){"
      "var r=s.getBoundingClientRect();return r.width.toFixed(1)+'x'+r.height.toFixed(1);})"
      ".join(' ')",
      error, window_width));
  std::vector<Box> boxes;
  for (std::string item; list >> item;) {
    Box b;
    std::sscanf(item.c_str(), "%lfx%lf", &b.width, &b.height);
    boxes.push_back(b);
  }
  return boxes;
}

// How wide the page lays out in a `window_width` px window (px; wider than the window means a
// horizontal scroll bar), or −1 when it did not render.
inline double renderedPageWidth(const fs::path& html, std::string* error = nullptr,
                                int window_width = 1400) {
  const std::string v =
      renderedValue(html, "document.documentElement.scrollWidth", error, window_width);
  return v.empty() ? -1.0 : std::stod(v);
}

// How many of the boxes are empty (no width or no height).
inline std::size_t emptyBoxes(const std::vector<Box>& boxes) {
  std::size_t n = 0;
  for (const Box& b : boxes) n += !(b.width > 1.0 && b.height > 1.0);
  return n;
}

// A screenshot of the page (1400 px wide, `height` px tall) as a PNG.
inline bool screenshot(const fs::path& html, const fs::path& png, int height = 3000) {
  fs::create_directories(png.parent_path());
  const reports::BrowserRun run = reports::runChromium(
      {fmt::format("--window-size=1400,{}", height), "--hide-scrollbars",
       "--screenshot=" + fs::absolute(png).string(), reports::fileUrl(html.string())},
      120.0, "screenshot of " + html.string());
  return run.exit_code == 0 && fs::exists(png) && fs::file_size(png) > 0;
}

// The fraction of pixels darker than light grey on the first page of a PDF, rendered by
// pdftoppm (grey, 40 dpi, PGM); -1 when it cannot be rendered. A blank page gives 0.
inline double inkOnFirstPage(const fs::path& pdf, const fs::path& png_artefact = {}) {
  const fs::path prefix = fs::temp_directory_path() / fmt::format("ecpd_page_{}", ::getpid());
  const std::string cmd =
      fmt::format("pdftoppm -f 1 -l 1 -singlefile -r 40 -gray '{}' '{}' 2>/dev/null", pdf.string(),
                  prefix.string());
  if (std::system(cmd.c_str()) != 0) return -1;
  if (!png_artefact.empty()) {
    fs::create_directories(png_artefact.parent_path());
    const std::string png =
        fmt::format("pdftoppm -f 1 -l 1 -singlefile -r 80 -png '{}' '{}' 2>/dev/null", pdf.string(),
                    (png_artefact.parent_path() / png_artefact.stem()).string());
    if (std::system(png.c_str()) != 0) return -1;
  }
  const std::string pgm = slurp(prefix.string() + ".pgm");
  fs::remove(prefix.string() + ".pgm");
  // Binary PGM: "P5\n<w> <h>\n<max>\n" then w·h bytes.
  std::istringstream head(pgm);
  std::string magic;
  int w = 0, h = 0, max = 0;
  head >> magic >> w >> h >> max;
  if (magic != "P5" || w <= 0 || h <= 0 || max != 255) return -1;
  const std::size_t start = static_cast<std::size_t>(head.tellg()) + 1;
  if (pgm.size() < start + static_cast<std::size_t>(w) * h) return -1;
  std::size_t dark = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i)
    dark += static_cast<unsigned char>(pgm[start + i]) < 200;
  return static_cast<double>(dark) / (static_cast<double>(w) * h);
}

// The text of a PDF's first page (pdftotext), "" when it cannot be read.
inline std::string textOfFirstPage(const fs::path& pdf) {
  const fs::path txt = fs::temp_directory_path() / fmt::format("ecpd_page_{}.txt", ::getpid());
  const std::string cmd =
      fmt::format("pdftotext -f 1 -l 1 '{}' '{}' 2>/dev/null", pdf.string(), txt.string());
  if (std::system(cmd.c_str()) != 0) return "";
  const std::string text = slurp(txt);
  fs::remove(txt);
  return text;
}

inline fs::path artefactDir() { return fs::path(ECPD_ARTEFACT_DIR); }

}  // namespace ecpd::testing_support
