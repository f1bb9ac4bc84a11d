// A small line-chart writer for the training report's curves (loss terms,
// gradient norms, validation metrics over steps or epochs): SVG text with
// axes, ticks, a legend and one polyline per series, linear or log y.
//
//   LinePlot plot;
//   plot.title = "training loss";  plot.x_label = "step";  plot.log_y = true;
//   plot.series.push_back({"loss", steps, losses});
//   std::string svg = plot.ToSvg();
//
// Points with a non-finite coordinate (or y <= 0 on a log axis) are left
// out; a series that keeps no point is listed in the legend only.
#pragma once

#include <string>
#include <vector>

namespace ssli::solver {

struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;  // same size as x
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;
  int width = 760;  // pixels
  int height = 420;
  std::vector<PlotSeries> series;

  std::string ToSvg() const;
};

}  // namespace ssli::solver
