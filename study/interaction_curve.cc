#include "study/interaction_curve.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"

namespace ssli::study {
namespace {

bool IsRecord(const nlohmann::json& j) {
  return j.is_object() && j.contains("variant") && j["variant"].is_string() && j.contains("seed") &&
         j["seed"].is_number_integer() && j.contains("net_width") &&
         j["net_width"].is_number_integer() && j.contains("scene_passes") &&
         j["scene_passes"].is_number_integer();
}

auto Key(const CurvePoint& p) {
  return std::make_tuple(p.variant, p.net_width, p.seed, p.scene_passes);
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", v);
  return buffer;
}

}  // namespace

bool ReadCurveRecords(const std::string& dir, std::vector<CurvePoint>* points, std::string* error) {
  points->clear();
  std::error_code ec;
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") {
      paths.push_back(entry.path().string());
    }
  }
  if (ec) {
    *error = dir + ": " + ec.message();
    return false;
  }
  std::sort(paths.begin(), paths.end());
  for (const std::string& path : paths) {
    std::string text;
    if (!io::ReadFileToString(path, &text, error)) return false;
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) {
      *error = path + ": not valid JSON";
      return false;
    }
    if (!IsRecord(j)) continue;
    CurvePoint point;
    point.variant = j["variant"].get<std::string>();
    point.seed = j["seed"].get<int>();
    point.net_width = j["net_width"].get<int>();
    point.scene_passes = j["scene_passes"].get<long>();
    if (j.contains("val") && j["val"].is_object()) {
      for (const auto& [name, value] : j["val"].items()) {
        if (value.is_number()) point.val[name] = value.get<double>();
      }
    }
    points->push_back(std::move(point));
  }
  if (points->empty()) {
    *error = dir + ": no curve records (JSON files with variant, seed, net_width, scene_passes)";
    return false;
  }
  std::sort(points->begin(), points->end(),
            [](const CurvePoint& a, const CurvePoint& b) { return Key(a) < Key(b); });
  return true;
}

std::string CurveSeriesName(const CurvePoint& point) {
  return point.variant + " w" + std::to_string(point.net_width) + " seed " +
         std::to_string(point.seed);
}

LinePlot CurvePlot(const std::vector<CurvePoint>& points, const std::string& metric) {
  LinePlot plot;
  plot.title = "validation " + metric + " along training (no-A2A vs baseline, paired by seed)";
  plot.x_label = "scene passes";
  plot.y_label = metric;
  std::map<std::string, PlotSeries> series;
  std::vector<std::string> order;
  for (const CurvePoint& p : points) {  // sorted: each line's points come in pass order
    const auto value = p.val.find(metric);
    if (value == p.val.end()) continue;
    const std::string name = CurveSeriesName(p);
    if (series.count(name) == 0) order.push_back(name);
    PlotSeries& s = series[name];
    s.name = name;
    s.x.push_back(static_cast<double>(p.scene_passes));
    s.y.push_back(value->second);
  }
  for (const std::string& name : order) plot.series.push_back(series[name]);
  return plot;
}

std::string CurveTable(const std::vector<CurvePoint>& points, const std::string& metric) {
  std::vector<std::string> names;
  std::set<long> passes;
  std::map<std::pair<long, std::string>, double> cell;
  for (const CurvePoint& p : points) {
    const auto value = p.val.find(metric);
    if (value == p.val.end()) continue;
    const std::string name = CurveSeriesName(p);
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    passes.insert(p.scene_passes);
    cell[{p.scene_passes, name}] = value->second;
  }
  std::string out = "| scene passes |";
  std::string rule = "|---|";
  for (const std::string& name : names) {
    out += " " + name + " |";
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  for (long p : passes) {
    out += "| " + std::to_string(p) + " |";
    for (const std::string& name : names) {
      const auto it = cell.find({p, name});
      out += " " + (it == cell.end() ? std::string("-") : Number(it->second)) + " |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace ssli::study
