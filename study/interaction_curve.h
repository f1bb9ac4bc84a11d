// The records of scripts/interaction_curve (results/interaction/README.md,
// "Is it the budget or the width?"): one JSON file per variant, width, seed and
// point, {"variant", "seed", "net_width", "scene_passes", "val": {metric: value}},
// read back as points and drawn as one picture, one line per variant, width and
// seed, x = scene passes, y = a validation metric.
//
//   std::vector<CurvePoint> points;
//   if (!ReadCurveRecords("results/interaction_curve_held12_lt2", &points, &error)) ...
//   std::string svg = CurvePlot(points, "minFDE_6").ToSvg();
#pragma once

#include <map>
#include <string>
#include <vector>

#include "study/svg_plot.h"

namespace ssli::study {

struct CurvePoint {
  std::string variant;
  int seed = 0;
  int net_width = 0;
  long scene_passes = 0;
  std::map<std::string, double> val;  // metrics that are numbers; null ones are left out
};

// Every *.json in `dir` that has the four keys (other JSON files, e.g. a
// summary beside the records, are passed over), sorted by variant, width, seed
// and passes. False naming the file when one cannot be read or parsed, or when
// `dir` holds no record.
bool ReadCurveRecords(const std::string& dir, std::vector<CurvePoint>* points, std::string* error);

// "<variant> w<width> seed <seed>", the name of a point's line.
std::string CurveSeriesName(const CurvePoint& point);

// One series per line name, through the points that have `metric`, in
// scene-pass order.
LinePlot CurvePlot(const std::vector<CurvePoint>& points, const std::string& metric);

// A markdown table: one row per scene-pass count, one column per line.
std::string CurveTable(const std::vector<CurvePoint>& points, const std::string& metric);

}  // namespace ssli::study
