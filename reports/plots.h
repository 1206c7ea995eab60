#pragma once
// The report's figure panels, drawn by gnuplot (driven from here, SVG terminal) and embedded
// in report.html as inline SVG. One call per panel.
#include <string>
#include <vector>

namespace ecpd::reports {

struct Series {
  std::string title;
  std::vector<double> y;
  std::string style = "lines";  // gnuplot "with" style
};

struct Panel {
  std::string title;
  std::string xlabel = "t (s)";
  std::string ylabel;
  std::vector<double> x;
  std::vector<Series> series;
  std::vector<std::pair<double, double>> shaded;  // x intervals (the pushes)
};

// The panel as an SVG document (from gnuplot's svg terminal, 640×300). Throws
// std::runtime_error naming gnuplot's complaint when it cannot be drawn.
std::string plotSvg(const Panel& panel);

}  // namespace ecpd::reports
