#include "reports/plots.h"

#include <fmt/format.h>
#include <unistd.h>

#include "common/cleanup.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ecpd::reports {
namespace {

// A gnuplot string literal that stays data whatever the text holds. Gnuplot expands backquotes
// (shell commands) and backslash escapes inside double quotes, never inside single quotes, where
// the only special character is the quote itself, written twice. A control character would end
// the command line and start a new one, so it becomes a space.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) out += ' ';
    else out += c;
  }
  return out + "'";
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string plotSvg(const Panel& panel) { return plotSvgs({panel}).front(); }

std::vector<std::string> plotSvgs(const std::vector<Panel>& panels) {
  namespace fs = std::filesystem;
  if (panels.empty()) return {};
  const fs::path tmp = fs::temp_directory_path();
  removeStaleTemporaries(tmp.string(), "ecpd_plot_");
  std::string pattern = (tmp / (temporaryPrefix("ecpd_plot_") + "XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot make a temporary folder for gnuplot");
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
  std::string script;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& panel = panels[p];
    const fs::path data = dir / fmt::format("data{}.txt", p);
    {
      std::ofstream out(data);
      out.precision(9);
      for (std::size_t i = 0; i < panel.x.size(); ++i) {
        out << panel.x[i];
        for (const auto& s : panel.series) out << ' ' << (i < s.y.size() ? s.y[i] : 0.0);
        out << '\n';
      }
    }
    script += fmt::format(
        "reset\nset terminal svg size 640,300 dynamic noenhanced font 'sans,10'\nset output {}\n"
        "set title {}\nset xlabel {}\nset ylabel {}\nset grid\nset key outside right top\n",
        quoted((dir / fmt::format("out{}.svg", p)).string()), quoted(panel.title), quoted(panel.xlabel),
        quoted(panel.ylabel));
    int object = 1;
    for (const auto& [a, b] : panel.shaded)
      script += fmt::format("set object {} rect from {},graph 0 to {},graph 1 fc rgb '#dde8ff' fs solid 0.5 noborder behind\n",
                            object++, a, b);
    script += "plot ";
    for (std::size_t k = 0; k < panel.series.size(); ++k)
      script += fmt::format("{}{} using 1:{} with {} lw 1.5 title {}", k ? ", " : "", quoted(data.string()), k + 2,
                            panel.series[k].style, quoted(panel.series[k].title));
    script += "\nunset output\n";  // closes the SVG before the next panel
  }
  std::ofstream(dir / "plot.gp") << script;
  const std::string cmd = fmt::format("gnuplot {} 2>{}", (dir / "plot.gp").string(), (dir / "err.txt").string());
  const int rc = std::system(cmd.c_str());
  std::vector<std::string> svgs;
  for (std::size_t p = 0; p < panels.size(); ++p) svgs.push_back(slurp(dir / fmt::format("out{}.svg", p)));
  const std::string err = slurp(dir / "err.txt");
  for (std::size_t p = 0; p < panels.size(); ++p) {
    if (rc != 0 || svgs[p].empty())
      throw std::runtime_error("gnuplot could not draw '" + panels[p].title + "': " + err);
    // Inline in HTML: drop the XML prolog and doctype.
    const auto at = svgs[p].find("<svg");
    if (at != std::string::npos) svgs[p] = svgs[p].substr(at);
  }
  return svgs;
}

}  // namespace ecpd::reports
