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

// The panel's canvas (px) and its plot area, fixed so that a sample's pixel column is known
// before gnuplot draws it: the decimation below works in those pixels.
constexpr int kPanelWidthPx = 640, kPanelHeightPx = 300;
constexpr double kPlotLeft = 0.10, kPlotRight = 0.70, kPlotBottom = 0.15,
                 kPlotTop = 0.90;  // fractions of the canvas

// The samples of one series drawn over `columns` pixel columns spanning [x.front(), x.back()],
// as indices into x and y (increasing): per column the first, the smallest, the largest and
// the last finite sample (M4: a line through them rasterises as the full series does), then
// thinned where a run of them is straight to within `tolerance_px` vertically (a plot area
// of `height_px` over [y_low, y_high]); a sample that sticks out of that straight run by more
// is kept, so every visible peak and every crossing stays where it is. A non-finite sample is
// kept and breaks the line.
std::vector<std::size_t> drawnSamples(const std::vector<double>& x, const std::vector<double>& y,
                                      int columns, double height_px, double y_low, double y_high,
                                      double tolerance_px = 0.5);

// The panel as an SVG document (from gnuplot's svg terminal, kPanelWidthPx × kPanelHeightPx,
// with that explicit width and height; the page scales it), without its XML prolog. Each
// series is decimated with drawnSamples over the plot area's pixel columns. Throws
// std::runtime_error naming gnuplot's complaint when it cannot be drawn.
std::string plotSvg(const Panel& panel);
// Several panels, in order, each SVG as plotSvg gives it. They are drawn by at most
// `processes` gnuplot processes at once (0 = one per core), each drawing a contiguous share of
// the panels one after the other (each after a `reset`; starting gnuplot costs far more than
// drawing a panel, so a page's panels go to a few processes, never one each). What a panel's
// SVG holds does not depend on the number.
std::vector<std::string> plotSvgs(const std::vector<Panel>& panels, unsigned processes = 1);

}  // namespace ecpd::reports
