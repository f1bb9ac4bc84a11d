#include "study/ablation_curve.h"

#include <map>

namespace ssli::study {

std::vector<PlotSeries> LearningCurves(const std::vector<nlohmann::ordered_json>& results) {
  std::vector<std::string> order;
  std::map<std::string, std::string> label;
  // variant -> step -> values over seeds; variant -> seeds.
  std::map<std::string, std::map<int64_t, std::vector<double>>> points;
  std::map<std::string, size_t> seeds;
  for (const auto& r : results) {
    const std::string v = r.value("variant", "");
    if (!seeds.count(v)) order.push_back(v), label[v] = r.value("label", v);
    ++seeds[v];
    if (!r.contains("curve")) continue;
    for (const auto& point : r["curve"]) {
      if (point.size() == 2 && point[1].is_number())
        points[v][point[0].get<int64_t>()].push_back(point[1].get<double>());
    }
  }
  std::vector<PlotSeries> series;
  for (const std::string& v : order) {
    PlotSeries s;
    s.name = label[v];
    for (const auto& [step, values] : points[v]) {
      if (values.size() != seeds[v]) continue;  // not every seed got there
      double sum = 0;
      for (double x : values) sum += x;
      s.x.push_back(static_cast<double>(step));
      s.y.push_back(sum / values.size());
    }
    series.push_back(std::move(s));
  }
  return series;
}

std::string LearningCurveSvg(const std::vector<nlohmann::ordered_json>& results) {
  LinePlot plot;
  plot.title = "validation minFDE_6 (curated scenes, mean over seeds)";
  plot.x_label = "training step";
  plot.y_label = "minFDE_6 (m)";
  plot.series = LearningCurves(results);
  return plot.ToSvg();
}

}  // namespace ssli::study
