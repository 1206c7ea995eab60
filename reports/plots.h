#pragma once
// The report's figure panels, drawn by gnuplot (driven from here, SVG terminal) and embedded
// in report.html as inline SVG.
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

// The panel as an SVG document (from gnuplot's svg terminal, 640×300), without its XML
// prolog. Throws std::runtime_error naming gnuplot's complaint when it cannot be drawn.
std::string plotSvg(const Panel& panel);
// Several panels drawn by one gnuplot process (each after a `reset`; starting gnuplot costs
// far more than drawing a panel), in order; each SVG as plotSvg gives it.
std::vector<std::string> plotSvgs(const std::vector<Panel>& panels);

}  // namespace ecpd::reports
