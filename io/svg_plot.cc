#include "io/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace vantage::io {
namespace {

constexpr double kLeftPx = 80, kTopPx = 50, kBottomPx = 60, kLegendPx = 200;
constexpr double kChartWidthPx = 560, kChartHeightPx = 380;
constexpr double kMapMaxWidthPx = 640, kMapMaxHeightPx = 520;

// Coordinate text: 2 decimals, trailing zeros trimmed, "-0" printed as "0".
std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

double niceNumber(double x, bool round) {
  const double exponent = std::floor(std::log10(x));
  const double scale = std::pow(10.0, exponent);
  const double f = x / scale;
  double nice;
  if (round)
    nice = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  else
    nice = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
  return nice * scale;
}

struct Frame {
  double px0, py0, pw, ph;      // plot area in pixels
  double x_lo, x_hi, y_lo, y_hi;  // data range shown
  double sx(double x) const { return px0 + (x - x_lo) / (x_hi - x_lo) * pw; }
  double sy(double y) const { return py0 + ph - (y - y_lo) / (y_hi - y_lo) * ph; }
};

void openDocument(std::string& out, double width, double height, const std::string& title) {
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) + "\" height=\"" +
         num(height) + "\" viewBox=\"0 0 " + num(width) + " " + num(height) +
         "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out += "<text class=\"title\" x=\"" + num(width / 2) +
         "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\">" + xmlEscape(title) + "</text>\n";
}

void closeDocument(std::string& out) { out += "</svg>\n"; }

// Grid, ticks, tick labels and axis labels. `x_ticks` may be empty (bar charts label categories).
void drawAxes(std::string& out, const Frame& f, const std::vector<double>& x_ticks, double x_step,
              const std::vector<double>& y_ticks, double y_step, const std::string& x_label,
              const std::string& y_label) {
  out += "<g class=\"axes\" stroke=\"#cccccc\" stroke-width=\"0.5\">\n";
  for (double t : x_ticks)
    out += "<line x1=\"" + num(f.sx(t)) + "\" y1=\"" + num(f.py0) + "\" x2=\"" + num(f.sx(t)) +
           "\" y2=\"" + num(f.py0 + f.ph) + "\"/>\n";
  for (double t : y_ticks)
    out += "<line x1=\"" + num(f.px0) + "\" y1=\"" + num(f.sy(t)) + "\" x2=\"" + num(f.px0 + f.pw) +
           "\" y2=\"" + num(f.sy(t)) + "\"/>\n";
  out += "<rect x=\"" + num(f.px0) + "\" y=\"" + num(f.py0) + "\" width=\"" + num(f.pw) +
         "\" height=\"" + num(f.ph) + "\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>\n";
  out += "</g>\n<g class=\"tick-labels\" fill=\"#000000\">\n";
  for (double t : x_ticks)
    out += "<text x=\"" + num(f.sx(t)) + "\" y=\"" + num(f.py0 + f.ph + 16) +
           "\" text-anchor=\"middle\">" + tickLabel(t, x_step) + "</text>\n";
  for (double t : y_ticks)
    out += "<text x=\"" + num(f.px0 - 6) + "\" y=\"" + num(f.sy(t) + 4) + "\" text-anchor=\"end\">" +
           tickLabel(t, y_step) + "</text>\n";
  out += "</g>\n";
  out += "<text class=\"x-label\" x=\"" + num(f.px0 + f.pw / 2) + "\" y=\"" + num(f.py0 + f.ph + 40) +
         "\" text-anchor=\"middle\">" + xmlEscape(x_label) + "</text>\n";
  const double yx = 18, yy = f.py0 + f.ph / 2;
  out += "<text class=\"y-label\" x=\"" + num(yx) + "\" y=\"" + num(yy) +
         "\" text-anchor=\"middle\" transform=\"rotate(-90 " + num(yx) + " " + num(yy) + ")\">" +
         xmlEscape(y_label) + "</text>\n";
}

// Width of the legend column: room for the longest entry (about 7 px per character at 12 px).
double legendWidth(const std::vector<std::string>& names) {
  std::size_t longest = 0;
  for (const std::string& n : names) longest = std::max(longest, n.size());
  return std::max(kLegendPx, 15.0 + 28.0 + 7.0 * static_cast<double>(longest) + 10.0);
}

enum class Swatch { Line, Box, Dot };

void legendEntry(std::string& out, double x, double y, const std::string& colour,
                 const std::string& name, Swatch swatch) {
  out += "<g class=\"legend-entry\">";
  switch (swatch) {
    case Swatch::Line:
      out += "<line x1=\"" + num(x) + "\" y1=\"" + num(y) + "\" x2=\"" + num(x + 22) + "\" y2=\"" +
             num(y) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"/>";
      break;
    case Swatch::Box:
      out += "<rect x=\"" + num(x + 5) + "\" y=\"" + num(y - 6) + "\" width=\"12\" height=\"12\" fill=\"" +
             colour + "\"/>";
      break;
    case Swatch::Dot:
      out += "<circle cx=\"" + num(x + 11) + "\" cy=\"" + num(y) + "\" r=\"4\" fill=\"" + colour + "\"/>";
      break;
  }
  out += "<text x=\"" + num(x + 28) + "\" y=\"" + num(y + 4) + "\">" + xmlEscape(name) + "</text></g>\n";
}

// Ticks of `t` inside [lo, hi] (map plots show the exact region, not the rounded-out range).
std::vector<double> ticksWithin(const AxisTicks& t, double lo, double hi) {
  std::vector<double> out;
  const double eps = 1e-9 * (hi - lo);
  for (double v : t.values)
    if (v >= lo - eps && v <= hi + eps) out.push_back(v);
  return out;
}

}  // namespace

AxisTicks niceTicks(double lo, double hi, int target_intervals) {
  AxisTicks t;
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
  if (hi < lo) std::swap(lo, hi);
  const double mag = std::max(std::fabs(lo), std::fabs(hi));
  if (hi - lo <= 1e-12 * std::max(mag, 1e-300)) {
    const double d = mag > 0 ? 0.1 * mag : 1.0;
    lo -= d;
    hi += d;
  }
  const int n_target = std::max(1, target_intervals);
  const double range = niceNumber(hi - lo, false);
  t.step = niceNumber(range / n_target, true);
  t.lo = std::floor(lo / t.step + 1e-9) * t.step;
  t.hi = std::ceil(hi / t.step - 1e-9) * t.step;
  const long n = std::lround((t.hi - t.lo) / t.step);
  const long first = std::lround(t.lo / t.step);
  for (long k = 0; k <= n; ++k) t.values.push_back(static_cast<double>(first + k) * t.step);
  t.lo = t.values.front();
  t.hi = t.values.back();
  return t;
}

std::string tickLabel(double value, double step) {
  int decimals = 0;
  if (step > 0 && step < 1) decimals = std::min(12, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s(buf);
  if (std::fabs(value) < 0.5 * step && s.find_first_of("123456789") == std::string::npos && s[0] == '-')
    s.erase(0, 1);
  return s;
}

const char* seriesColour(int k) {
  static const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                         "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  const int n = static_cast<int>(sizeof kPalette / sizeof kPalette[0]);
  return kPalette[((k % n) + n) % n];
}

std::string xmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string lineChartSvg(const LineChart& chart) {
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const LineSeries& s : chart.series) {
    if (s.x.size() != s.y.size() || (!s.y_std.empty() && s.y_std.size() != s.y.size()))
      throw InputError("line chart '" + chart.title + "': series '" + s.name + "' has " +
                       std::to_string(s.x.size()) + " x, " + std::to_string(s.y.size()) + " y and " +
                       std::to_string(s.y_std.size()) + " std values: x and y must have the same length, "
                       "std none or the same");
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      x_lo = std::min(x_lo, s.x[k]);
      x_hi = std::max(x_hi, s.x[k]);
      const double d = s.y_std.empty() || !std::isfinite(s.y_std[k]) ? 0.0 : std::fabs(s.y_std[k]);
      y_lo = std::min(y_lo, s.y[k] - d);
      y_hi = std::max(y_hi, s.y[k] + d);
    }
  }
  if (!(x_lo <= x_hi)) x_lo = 0, x_hi = 1;
  if (!(y_lo <= y_hi)) y_lo = 0, y_hi = 1;
  if (chart.y_includes_zero) y_lo = std::min(y_lo, 0.0), y_hi = std::max(y_hi, 0.0);
  const AxisTicks xt = niceTicks(x_lo, x_hi, 8);
  const AxisTicks yt = niceTicks(y_lo, y_hi, 6);
  const Frame f{kLeftPx, kTopPx, kChartWidthPx, kChartHeightPx, xt.lo, xt.hi, yt.lo, yt.hi};

  std::vector<std::string> names;
  for (const LineSeries& s : chart.series) names.push_back(s.name);
  std::string out;
  openDocument(out, kLeftPx + kChartWidthPx + legendWidth(names), kTopPx + kChartHeightPx + kBottomPx, chart.title);
  drawAxes(out, f, xt.values, xt.step, yt.values, yt.step, chart.x_label, chart.y_label);

  for (std::size_t si = 0; si < chart.series.size(); ++si) {
    const LineSeries& s = chart.series[si];
    const std::string colour = seriesColour(static_cast<int>(si));
    out += "<g class=\"series\" data-name=\"" + xmlEscape(s.name) + "\">\n";
    // Runs of consecutive finite points; non-finite points break the line and the band.
    std::size_t k = 0;
    while (k < s.x.size()) {
      while (k < s.x.size() && !(std::isfinite(s.x[k]) && std::isfinite(s.y[k]))) ++k;
      const std::size_t begin = k;
      while (k < s.x.size() && std::isfinite(s.x[k]) && std::isfinite(s.y[k])) ++k;
      const std::size_t end = k;
      if (begin == end) continue;
      if (!s.y_std.empty()) {
        std::string pts;
        for (std::size_t j = begin; j < end; ++j) {
          const double d = std::isfinite(s.y_std[j]) ? std::fabs(s.y_std[j]) : 0.0;
          pts += num(f.sx(s.x[j])) + "," + num(f.sy(s.y[j] + d)) + " ";
        }
        for (std::size_t j = end; j-- > begin;) {
          const double d = std::isfinite(s.y_std[j]) ? std::fabs(s.y_std[j]) : 0.0;
          pts += num(f.sx(s.x[j])) + "," + num(f.sy(s.y[j] - d)) + " ";
        }
        pts.pop_back();
        out += "<polygon class=\"band\" points=\"" + pts + "\" fill=\"" + colour +
               "\" fill-opacity=\"0.18\" stroke=\"none\"/>\n";
      }
      std::string pts;
      for (std::size_t j = begin; j < end; ++j) pts += num(f.sx(s.x[j])) + "," + num(f.sy(s.y[j])) + " ";
      pts.pop_back();
      out += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + colour +
             "\" stroke-width=\"1.8\"/>\n";
      if (chart.markers)
        for (std::size_t j = begin; j < end; ++j)
          out += "<circle cx=\"" + num(f.sx(s.x[j])) + "\" cy=\"" + num(f.sy(s.y[j])) + "\" r=\"2.5\" fill=\"" +
                 colour + "\"/>\n";
    }
    out += "</g>\n";
  }
  out += "<g class=\"legend\">\n";
  for (std::size_t si = 0; si < chart.series.size(); ++si)
    legendEntry(out, kLeftPx + kChartWidthPx + 15, kTopPx + 12 + 20.0 * static_cast<double>(si),
                seriesColour(static_cast<int>(si)), chart.series[si].name, Swatch::Line);
  out += "</g>\n";
  closeDocument(out);
  return out;
}

std::string barChartSvg(const BarChart& chart) {
  const std::size_t n = chart.categories.size();
  double v_lo = 0.0, v_hi = 0.0;
  for (const BarSeries& s : chart.series) {
    if (s.values.size() != n)
      throw InputError("bar chart '" + chart.title + "': series '" + s.name + "' has " +
                       std::to_string(s.values.size()) + " values: must have one per category (" +
                       std::to_string(n) + ")");
    for (double v : s.values)
      if (std::isfinite(v)) v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
  }
  if (std::isfinite(chart.y_max)) v_hi = std::max(v_hi, chart.y_max);
  if (v_hi <= v_lo) v_hi = v_lo + 1.0;
  const AxisTicks yt = niceTicks(v_lo, v_hi, 5);
  const Frame f{kLeftPx, kTopPx, kChartWidthPx, kChartHeightPx, 0.0, std::max<double>(1.0, double(n)), yt.lo, yt.hi};

  std::vector<std::string> names;
  for (const BarSeries& s : chart.series) names.push_back(s.name);
  std::string out;
  openDocument(out, kLeftPx + kChartWidthPx + legendWidth(names), kTopPx + kChartHeightPx + kBottomPx, chart.title);
  drawAxes(out, f, {}, 1.0, yt.values, yt.step, chart.x_label, chart.y_label);
  out += "<g class=\"category-labels\">\n";
  for (std::size_t c = 0; c < n; ++c)
    out += "<text x=\"" + num(f.sx(double(c) + 0.5)) + "\" y=\"" + num(f.py0 + f.ph + 16) +
           "\" text-anchor=\"middle\">" + xmlEscape(chart.categories[c]) + "</text>\n";
  out += "</g>\n";
  const double m = std::max<double>(1.0, double(chart.series.size()));
  const double bar_w = 0.8 / m;
  const double base = std::clamp(0.0, yt.lo, yt.hi);
  for (std::size_t si = 0; si < chart.series.size(); ++si) {
    const BarSeries& s = chart.series[si];
    out += "<g class=\"series\" data-name=\"" + xmlEscape(s.name) + "\" fill=\"" +
           seriesColour(static_cast<int>(si)) + "\">\n";
    for (std::size_t c = 0; c < n; ++c) {
      const double v = s.values[c];
      if (!std::isfinite(v)) continue;
      const double x0 = f.sx(double(c) + 0.1 + bar_w * double(si));
      const double x1 = f.sx(double(c) + 0.1 + bar_w * double(si + 1));
      const double y0 = f.sy(std::max(v, base)), y1 = f.sy(std::min(v, base));
      out += "<rect class=\"bar\" x=\"" + num(x0) + "\" y=\"" + num(y0) + "\" width=\"" + num(x1 - x0) +
             "\" height=\"" + num(y1 - y0) + "\"><title>" + xmlEscape(s.name) + " " +
             xmlEscape(chart.categories[c]) + ": " + tickLabel(v, yt.step / 10) + "</title></rect>\n";
    }
    out += "</g>\n";
  }
  out += "<g class=\"legend\">\n";
  for (std::size_t si = 0; si < chart.series.size(); ++si)
    legendEntry(out, kLeftPx + kChartWidthPx + 15, kTopPx + 12 + 20.0 * double(si),
                seriesColour(static_cast<int>(si)), chart.series[si].name, Swatch::Box);
  out += "</g>\n";
  closeDocument(out);
  return out;
}

std::string mapPlotSvg(const MapPlot& plot) {
  Eigen::Vector2d lo = plot.region_min_m.cwiseMin(plot.region_max_m);
  Eigen::Vector2d hi = plot.region_min_m.cwiseMax(plot.region_max_m);
  const double half = 0.5 * plot.square_size_m;
  for (const MapSquare& q : plot.squares) {
    if (q.colour_class < 0 || q.colour_class >= static_cast<int>(plot.classes.size()))
      throw InputError("map plot '" + plot.title + "': square colour class " + std::to_string(q.colour_class) +
                       ": must be in [0, " + std::to_string(plot.classes.size()) + ")");
    lo = lo.cwiseMin(q.center_m - Eigen::Vector2d::Constant(half));
    hi = hi.cwiseMax(q.center_m + Eigen::Vector2d::Constant(half));
  }
  auto extend = [&](const std::vector<Eigen::Vector2d>& pts) {
    for (const Eigen::Vector2d& p : pts)
      if (p.allFinite()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  };
  for (const MapTrack& t : plot.tracks) extend(t.points_m);
  for (const MapMarkers& m : plot.markers) {
    if (!m.labels.empty() && m.labels.size() != m.points_m.size())
      throw InputError("map plot '" + plot.title + "': markers '" + m.name + "' have " +
                       std::to_string(m.labels.size()) + " labels for " + std::to_string(m.points_m.size()) +
                       " points: must be none or one per point");
    extend(m.points_m);
  }
  if (!lo.allFinite() || !hi.allFinite()) lo.setZero(), hi.setOnes();
  for (int a = 0; a < 2; ++a)
    if (hi[a] - lo[a] < 1e-9) lo[a] -= 1.0, hi[a] += 1.0;
  const Eigen::Vector2d pad = 0.03 * (hi - lo);
  lo -= pad;
  hi += pad;
  const double scale = std::min(kMapMaxWidthPx / (hi.x() - lo.x()), kMapMaxHeightPx / (hi.y() - lo.y()));
  const double pw = (hi.x() - lo.x()) * scale, ph = (hi.y() - lo.y()) * scale;
  const Frame f{kLeftPx, kTopPx, pw, ph, lo.x(), hi.x(), lo.y(), hi.y()};
  // Same tick step on both axes: the finer of the two nice steps.
  const AxisTicks xt0 = niceTicks(lo.x(), hi.x(), 8), yt0 = niceTicks(lo.y(), hi.y(), 8);
  const double step = std::min(xt0.step, yt0.step);
  const AxisTicks xt = niceTicks(lo.x(), hi.x(), std::max(1, int(std::lround((hi.x() - lo.x()) / step))));
  const AxisTicks yt = niceTicks(lo.y(), hi.y(), std::max(1, int(std::lround((hi.y() - lo.y()) / step))));

  std::vector<std::string> names;
  for (const MapTrack& t : plot.tracks) names.push_back(t.name);
  for (const MapMarkers& m : plot.markers) names.push_back(m.name);
  for (const ColourClass& c : plot.classes) names.push_back(c.label);
  std::string out;
  openDocument(out, kLeftPx + pw + legendWidth(names), kTopPx + ph + kBottomPx, plot.title);
  drawAxes(out, f, ticksWithin(xt, lo.x(), hi.x()), xt.step, ticksWithin(yt, lo.y(), hi.y()), yt.step,
           plot.x_label, plot.y_label);

  const std::string side = num(plot.square_size_m * scale);
  for (std::size_t c = 0; c < plot.classes.size(); ++c) {
    std::string group;
    for (const MapSquare& q : plot.squares) {
      if (q.colour_class != static_cast<int>(c)) continue;
      group += "<rect class=\"voxel\" x=\"" + num(f.sx(q.center_m.x() - half)) + "\" y=\"" +
               num(f.sy(q.center_m.y() + half)) + "\" width=\"" + side + "\" height=\"" + side + "\"/>\n";
    }
    if (!group.empty())
      out += "<g class=\"voxels\" data-name=\"" + xmlEscape(plot.classes[c].label) + "\" fill=\"" +
             plot.classes[c].colour + "\">\n" + group + "</g>\n";
  }
  if (plot.draw_region) {
    const Eigen::Vector2d a = plot.region_min_m.cwiseMin(plot.region_max_m);
    const Eigen::Vector2d b = plot.region_min_m.cwiseMax(plot.region_max_m);
    out += "<rect class=\"region\" x=\"" + num(f.sx(a.x())) + "\" y=\"" + num(f.sy(b.y())) + "\" width=\"" +
           num((b.x() - a.x()) * scale) + "\" height=\"" + num((b.y() - a.y()) * scale) +
           "\" fill=\"none\" stroke=\"#555555\" stroke-dasharray=\"6 4\" stroke-width=\"1\"/>\n";
  }
  for (const MapTrack& t : plot.tracks) {
    out += "<g class=\"track\" data-name=\"" + xmlEscape(t.name) + "\">\n";
    std::size_t k = 0;
    while (k < t.points_m.size()) {
      while (k < t.points_m.size() && !t.points_m[k].allFinite()) ++k;
      std::string pts;
      while (k < t.points_m.size() && t.points_m[k].allFinite()) {
        pts += num(f.sx(t.points_m[k].x())) + "," + num(f.sy(t.points_m[k].y())) + " ";
        ++k;
      }
      if (pts.empty()) continue;
      pts.pop_back();
      out += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + t.colour + "\" stroke-width=\"" +
             num(t.width_px) + "\" stroke-linejoin=\"round\"/>\n";
    }
    out += "</g>\n";
  }
  for (const MapMarkers& m : plot.markers) {
    out += "<g class=\"markers\" data-name=\"" + xmlEscape(m.name) + "\" fill=\"" + m.colour + "\">\n";
    for (std::size_t k = 0; k < m.points_m.size(); ++k) {
      const Eigen::Vector2d& p = m.points_m[k];
      if (!p.allFinite()) continue;
      out += "<circle cx=\"" + num(f.sx(p.x())) + "\" cy=\"" + num(f.sy(p.y())) + "\" r=\"" + num(m.radius_px) +
             "\"/>\n";
      if (!m.labels.empty() && !m.labels[k].empty())
        out += "<text x=\"" + num(f.sx(p.x()) + m.radius_px + 1) + "\" y=\"" + num(f.sy(p.y()) - m.radius_px) +
               "\" font-size=\"9\">" + xmlEscape(m.labels[k]) + "</text>\n";
    }
    out += "</g>\n";
  }
  out += "<g class=\"legend\">\n";
  double y = kTopPx + 12;
  const double x = kLeftPx + pw + 15;
  for (const MapTrack& t : plot.tracks) legendEntry(out, x, y, t.colour, t.name, Swatch::Line), y += 20;
  for (const MapMarkers& m : plot.markers) legendEntry(out, x, y, m.colour, m.name, Swatch::Dot), y += 20;
  for (const ColourClass& c : plot.classes) legendEntry(out, x, y, c.colour, c.label, Swatch::Box), y += 20;
  out += "</g>\n";
  closeDocument(out);
  return out;
}

}  // namespace vantage::io
