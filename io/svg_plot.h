#pragma once
// A small dependency-free SVG chart writer for the reports: line charts with several series and
// optional mean +/- std bands, grouped bar charts, and plots in metric coordinates with equal
// aspect (the path over the map). Each function returns a whole standalone SVG document; nothing
// is written to disk here. Non-finite values are skipped (they break a line, a bar is not drawn).
//
// Elements carry classes so that tools and tests can find them: one <g class="series"> per line
// series, one <rect class="bar"> per drawn bar, one <g class="legend-entry"> per legend entry,
// one <rect class="voxel"> per map square, one <g class="track"> per map polyline and one
// <g class="markers"> per marker set.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vantage::io {

// Axis ticks at 1, 2 or 5 x 10^k steps, covering [lo, hi] with about `target_intervals`
// intervals: `lo`/`hi` are the rounded-out ends, `values` the ticks from lo to hi inclusive.
// A degenerate range (lo == hi) is widened around the value; non-finite input gives 0..1.
struct AxisTicks {
  double lo = 0.0, hi = 1.0, step = 0.2;
  std::vector<double> values;
};
AxisTicks niceTicks(double lo, double hi, int target_intervals = 5);

// Tick label of `value` with as many decimals as `step` needs (C locale, "-0" printed as "0").
std::string tickLabel(double value, double step);

// Fill colour of series k (a fixed palette of 8 colours, cycled).
const char* seriesColour(int k);

// Text with &, <, >, " and ' escaped for XML.
std::string xmlEscape(const std::string& text);

struct LineSeries {
  std::string name;           // legend text
  std::vector<double> x, y;   // same length
  std::vector<double> y_std;  // empty (no band) or same length: a band y - std .. y + std
};

struct LineChart {
  std::string title;
  std::string x_label, y_label;  // with units, e.g. "path length [m]"
  std::vector<LineSeries> series;
  bool y_includes_zero = false;  // force 0 into the y range
  bool markers = true;           // a dot at every point
};
// InputError when a series has x, y (or a non-empty y_std) of different lengths.
std::string lineChartSvg(const LineChart& chart);

struct BarSeries {
  std::string name;
  std::vector<double> values;  // one per category
};

struct BarChart {
  std::string title;
  std::string x_label, y_label;
  std::vector<std::string> categories;  // labels under each group
  std::vector<BarSeries> series;        // side by side within each category
  double y_max = std::numeric_limits<double>::quiet_NaN();  // fixed top (e.g. 100 %); NaN: auto
};
// InputError when a series has not one value per category.
std::string barChartSvg(const BarChart& chart);

struct MapSquare {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  int colour_class = 0;  // index into MapPlot::classes
};

struct ColourClass {
  std::string label;   // legend text
  std::string colour;  // "#rrggbb"
};

struct MapTrack {
  std::string name;
  std::vector<Eigen::Vector2d> points_m;
  std::string colour = "#000000";
  double width_px = 1.5;
};

struct MapMarkers {
  std::string name;
  std::vector<Eigen::Vector2d> points_m;
  std::vector<std::string> labels;  // empty, or one short text per point
  std::string colour = "#d62728";
  double radius_px = 3.5;
};

struct MapPlot {
  std::string title;
  std::string x_label, y_label;
  double square_size_m = 0.5;      // edge of every square
  std::vector<MapSquare> squares;  // drawn first
  std::vector<ColourClass> classes;  // legend of the squares (every class is listed)
  std::vector<MapTrack> tracks;
  std::vector<MapMarkers> markers;
  // Region always shown (e.g. the exploration box), metres; everything drawn is added to it.
  Eigen::Vector2d region_min_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d region_max_m = Eigen::Vector2d::Zero();
  bool draw_region = true;  // dashed outline of the region
};
// One metre is the same length on both axes. InputError when a square's class is out of range
// or marker labels are not one per point.
std::string mapPlotSvg(const MapPlot& plot);

}  // namespace vantage::io
