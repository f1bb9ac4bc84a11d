#include "study/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <glog/logging.h>

#include "io/xml_text.h"

namespace ssli::study {
namespace {

constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr int kNumColours = sizeof(kColours) / sizeof(kColours[0]);

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

std::string Coordinate(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

// Round tick positions covering [lo, hi]: steps of 1, 2 or 5 times a power of ten.
std::vector<double> Ticks(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

// A range with some room, never empty.
void Widen(double* lo, double* hi) {
  if (!(*lo < *hi)) {
    const double pad = std::max(1.0, std::abs(*lo) * 0.1);
    *lo -= pad;
    *hi += pad;
  }
}

}  // namespace

std::string LinePlot::ToSvg() const {
  // Legend entries at ~7 px per character of the 12 px font; a right axis
  // takes 60 px for its labels before the legend.
  size_t longest = 0;
  bool any_right = false;
  for (const PlotSeries& s : series) {
    longest = std::max(longest, s.name.size());
    any_right = any_right || s.right_axis;
  }
  const double axis2 = any_right ? 60 : 0;
  const double legend_w = 36 + 7.0 * std::max<size_t>(longest, 20) + 12;
  const double left = 70, top = 36, bottom = 50;
  const double plot_w = std::max(50.0, width - left - 180.0);  // as if the legend took 180 px
  const double right = axis2 + legend_w;
  const double full_w = left + plot_w + right;
  const double plot_h = std::max(50.0, height - top - bottom);

  auto keep = [this](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0);
  };
  auto ty = [this](double y) { return log_y ? std::log10(y) : y; };
  auto keep2 = [](double x, double y) { return std::isfinite(x) && std::isfinite(y); };
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo, y2_lo = x_lo, y2_hi = -x_lo;
  for (const PlotSeries& s : series) {
    CHECK_EQ(s.x.size(), s.y.size()) << "series " << s.name;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!(s.right_axis ? keep2(s.x[i], s.y[i]) : keep(s.x[i], s.y[i]))) continue;
      x_lo = std::min(x_lo, s.x[i]), x_hi = std::max(x_hi, s.x[i]);
      if (s.right_axis) {
        y2_lo = std::min(y2_lo, s.y[i]), y2_hi = std::max(y2_hi, s.y[i]);
      } else {
        y_lo = std::min(y_lo, ty(s.y[i])), y_hi = std::max(y_hi, ty(s.y[i]));
      }
    }
  }
  const bool empty = !std::isfinite(x_lo);
  if (empty) x_lo = 0, x_hi = 1;
  if (!std::isfinite(y_lo)) y_lo = 0, y_hi = 1;
  if (!std::isfinite(y2_lo)) y2_lo = 0, y2_hi = 1;
  Widen(&x_lo, &x_hi);
  Widen(&y_lo, &y_hi);
  Widen(&y2_lo, &y2_hi);
  if (!log_y) {
    const double pad = 0.05 * (y_hi - y_lo);
    y_lo -= pad, y_hi += pad;
  }
  if (std::isfinite(y2_min) && std::isfinite(y2_max) && y2_min < y2_max) {
    y2_lo = y2_min, y2_hi = y2_max;
  }
  const double pad2 = 0.05 * (y2_hi - y2_lo);
  y2_lo -= pad2, y2_hi += pad2;
  auto px = [&](double x) { return left + (x - x_lo) / (x_hi - x_lo) * plot_w; };
  auto py = [&](double y) { return top + (1.0 - (y - y_lo) / (y_hi - y_lo)) * plot_h; };
  auto py2 = [&](double y) { return top + (1.0 - (y - y2_lo) / (y2_hi - y2_lo)) * plot_h; };

  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Coordinate(full_w) +
         "\" height=\"" + std::to_string(height) +
         "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + Coordinate(left + plot_w / 2) +
         "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + io::XmlEscaped(title) +
         "</text>\n";
  // Grid and ticks.
  for (double t : Ticks(x_lo, x_hi, 6)) {
    const std::string x = Coordinate(px(t));
    svg += "<line x1=\"" + x + "\" y1=\"" + Coordinate(top) + "\" x2=\"" + x + "\" y2=\"" +
           Coordinate(top + plot_h) + "\" stroke=\"#e0e0e0\"/>\n";
    svg += "<text x=\"" + x + "\" y=\"" + Coordinate(top + plot_h + 16) +
           "\" text-anchor=\"middle\">" + Number(t) + "</text>\n";
  }
  const std::vector<double> y_ticks = log_y && y_hi - y_lo >= 1.0
                                          ? Ticks(std::ceil(y_lo), std::floor(y_hi), 6)
                                          : Ticks(y_lo, y_hi, 6);
  for (double t : y_ticks) {
    if (log_y && y_hi - y_lo >= 1.0 && t != std::floor(t)) continue;  // decades only
    const std::string y = Coordinate(py(t));
    svg += "<line x1=\"" + Coordinate(left) + "\" y1=\"" + y + "\" x2=\"" +
           Coordinate(left + plot_w) + "\" y2=\"" + y + "\" stroke=\"#e0e0e0\"/>\n";
    svg += "<text x=\"" + Coordinate(left - 6) + "\" y=\"" + Coordinate(py(t) + 4) +
           "\" text-anchor=\"end\">" + Number(log_y ? std::pow(10.0, t) : t) + "</text>\n";
  }
  svg += "<rect x=\"" + Coordinate(left) + "\" y=\"" + Coordinate(top) + "\" width=\"" +
         Coordinate(plot_w) + "\" height=\"" + Coordinate(plot_h) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
  svg += "<text x=\"" + Coordinate(left + plot_w / 2) + "\" y=\"" + Coordinate(height - 12.0) +
         "\" text-anchor=\"middle\">" + io::XmlEscaped(x_label) + "</text>\n";
  svg += "<text transform=\"translate(16," + Coordinate(top + plot_h / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" +
         io::XmlEscaped(y_label + (log_y ? " (log)" : "")) + "</text>\n";
  if (any_right) {
    for (double t : Ticks(y2_lo, y2_hi, 6)) {
      svg += "<line x1=\"" + Coordinate(left + plot_w) + "\" y1=\"" + Coordinate(py2(t)) +
             "\" x2=\"" + Coordinate(left + plot_w + 5) + "\" y2=\"" + Coordinate(py2(t)) +
             "\" stroke=\"black\"/>\n";
      svg += "<text x=\"" + Coordinate(left + plot_w + 8) + "\" y=\"" + Coordinate(py2(t) + 4) +
             "\">" + Number(t) + "</text>\n";
    }
    svg += "<text transform=\"translate(" + Coordinate(left + plot_w + axis2 - 8) + "," +
           Coordinate(top + plot_h / 2) + ") rotate(90)\" text-anchor=\"middle\">" +
           io::XmlEscaped(y2_label) + "</text>\n";
  }
  // Series and legend.
  for (size_t s = 0; s < series.size(); ++s) {
    const char* colour = kColours[s % kNumColours];
    std::string points;
    int kept = 0;
    for (size_t i = 0; i < series[s].x.size(); ++i) {
      if (!(series[s].right_axis ? keep2(series[s].x[i], series[s].y[i])
                                 : keep(series[s].x[i], series[s].y[i])))
        continue;
      if (kept++ > 0) points += ' ';
      points += Coordinate(px(series[s].x[i]));
      points += ',';
      points += Coordinate(series[s].right_axis ? py2(series[s].y[i]) : py(ty(series[s].y[i])));
    }
    if (kept == 1) {
      const size_t comma = points.find(',');
      svg += "<circle cx=\"" + points.substr(0, comma) + "\" cy=\"" + points.substr(comma + 1) +
             "\" r=\"3\" fill=\"" + colour + "\"/>\n";
    } else if (kept > 1) {
      svg += "<polyline fill=\"none\" stroke=\"" + std::string(colour) + "\" stroke-width=\"1.5\"" +
             (series[s].right_axis ? " stroke-dasharray=\"5 3\"" : "") + " points=\"" + points +
             "\"/>\n";
    }
    const double ly = top + 10 + 18.0 * s, lx = left + plot_w + axis2;
    svg += "<line x1=\"" + Coordinate(lx + 12) + "\" y1=\"" + Coordinate(ly) + "\" x2=\"" +
           Coordinate(lx + 32) + "\" y2=\"" + Coordinate(ly) + "\" stroke=\"" + colour +
           "\" stroke-width=\"2\"" + (series[s].right_axis ? " stroke-dasharray=\"5 3\"" : "") +
           "/>\n";
    svg += "<text x=\"" + Coordinate(lx + 36) + "\" y=\"" + Coordinate(ly + 4) + "\">" +
           io::XmlEscaped(series[s].name + (series[s].right_axis ? " (right axis)" : "")) +
           "</text>\n";
  }
  if (empty) {
    svg += "<text x=\"" + Coordinate(left + plot_w / 2) + "\" y=\"" + Coordinate(top + plot_h / 2) +
           "\" text-anchor=\"middle\" fill=\"#888\">no data</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace ssli::study
