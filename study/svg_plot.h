// A small line-chart writer for the training report's curves (loss terms,
// gradient norms, validation metrics over steps or epochs): SVG text with
// axes, ticks, a legend and one polyline per series, linear or log y. A
// series may use a second, linear y axis on the right (e.g. a miss rate next
// to distances in metres). The legend is sized to its longest name, so no
// entry is clipped: the picture grows wider instead.
//
//   LinePlot plot;
//   plot.title = "training loss";  plot.x_label = "step";  plot.log_y = true;
//   plot.series.push_back({"loss", steps, losses});
//   std::string svg = plot.ToSvg();
//
// Points with a non-finite coordinate (or y <= 0 on a log axis) are left
// out; a series that keeps no point is listed in the legend only.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace ssli::study {

struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;    // same size as x
  bool right_axis = false;  // on the second y axis (LinePlot::y2_label), linear
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::string y2_label;  // the right axis, drawn when a series uses it
  // The right axis' range; both finite: fixed (e.g. 0..1 for a fraction),
  // else from its series.
  double y2_min = std::numeric_limits<double>::quiet_NaN();
  double y2_max = std::numeric_limits<double>::quiet_NaN();
  bool log_y = false;
  int width = 760;  // pixels, with a legend of names up to ~20 characters (wider for longer)
  int height = 420;
  std::vector<PlotSeries> series;

  std::string ToSvg() const;
};

}  // namespace ssli::study
