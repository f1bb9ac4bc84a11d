#include "metrics/metrics_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <glog/logging.h>

#include "io/atomic_file.h"

namespace ssli::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void AddScene(const SceneMetrics& s, TargetSetMetrics* set) {
  if (set->scenes == 0) {
    set->box_cam = true;
    set->min_target_modes = set->max_target_modes = s.target_modes;
  }
  set->min_target_modes = std::min(set->min_target_modes, s.target_modes);
  set->max_target_modes = std::max(set->max_target_modes, s.target_modes);
  ++set->scenes;
  if (s.num_cam_agents >= 2) ++set->cam_scenes;
  if (s.target_k1.evaluated) set->k1.Add(s.target_k1);
  if (s.target_k6.evaluated) set->k6.Add(s.target_k6);
  set->cam_1_events += s.cam_1;
  set->cam_6_events += s.cam_6;
  if (s.box_cam_1 < 0 || s.box_cam_6 < 0) {
    set->box_cam = false;
  } else {
    set->box_cam_1_events += s.box_cam_1;
    set->box_cam_6_events += s.box_cam_6;
  }
}

// JSON number, or null for NaN (JSON has no NaN).
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

void TargetKeys(const TargetSetMetrics& set, nlohmann::json* j) {
  (*j)["minADE_1"] = Number(set.k1.MinAde());
  (*j)["minFDE_1"] = Number(set.k1.MinFde());
  (*j)["MR_1"] = Number(set.k1.MissRate());
  (*j)["minADE_6"] = Number(set.k6.MinAde());
  (*j)["minFDE_6"] = Number(set.k6.MinFde());
  (*j)["MR_6"] = Number(set.k6.MissRate());
  (*j)["brier_minFDE_6"] = Number(set.k6.BrierMinFde());
  (*j)["brier_minFDE_1"] = Number(set.k1.BrierMinFde());
  (*j)["p_minFDE_6"] = Number(set.k6.PMinFde());
  (*j)["p_MR_6"] = Number(set.k6.PMissRate());
  (*j)["target_modes"] = {{"min", set.min_target_modes}, {"max", set.max_target_modes}};
  (*j)["CAM_1"] = Number(set.Cam1());
  (*j)["CAM_6"] = Number(set.Cam6());
  if (set.box_cam) {
    (*j)["box_CAM_1"] = Number(set.BoxCam1());
    (*j)["box_CAM_6"] = Number(set.BoxCam6());
  }
}

// The per-class figures of one group of agents (SPEC §7 definitions).
nlohmann::json ClassDisplacementJson(const DisplacementMeans& k1, const DisplacementMeans& k6) {
  nlohmann::json j;
  j["count"] = k6.count();
  j["minADE_1"] = Number(k1.MinAde());
  j["minFDE_1"] = Number(k1.MinFde());
  j["minADE_6"] = Number(k6.MinAde());
  j["minFDE_6"] = Number(k6.MinFde());
  j["MR_6"] = Number(k6.MissRate());
  return j;
}

// {"car": {...}, ...}: the classes with agents (see the header).
nlohmann::json PerClassJson(const PerClassMetrics& classes) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [cls, c] : classes) {
    if (c.agents() == 0) continue;
    nlohmann::json e;
    e["agents"] = ClassDisplacementJson(c.k1, c.k6);
    e["targets"] = ClassDisplacementJson(c.target_k1, c.target_k6);
    e["unevaluated"] = c.unevaluated;
    e["partial_future"] = c.partial_future;
    j[io::AgentClassName(cls)] = std::move(e);
  }
  return j;
}

nlohmann::json DisplacementJson(const AgentDisplacement& d) {
  if (!d.evaluated) return nlohmann::json();
  nlohmann::json j;
  j["mode"] = d.mode;
  j["minADE"] = d.ade;
  j["minFDE"] = d.fde;
  j["miss"] = d.miss;
  j["fde_step"] = d.fde_step;
  j["probability"] = Number(d.probability);
  j["brier_minFDE"] = Number(d.brier_fde);
  return j;
}

// "1.234", or "n/a" for NaN.
std::string Fixed(double v, int digits = 3) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// "+3.4%" improvement of `value` over `base` (lower is better).
std::string Improvement(double value, double base) {
  if (!std::isfinite(value) || !std::isfinite(base) || base == 0.0) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%+.1f%%", 100.0 * (base - value) / base);
  return buf;
}

// A plain-text table with a header row, columns padded to their widest cell;
// a " | " before each column in `bars`, two spaces before the others.
std::string Table(const std::vector<std::vector<std::string>>& rows,
                  const std::vector<size_t>& bars = {1, 3}) {
  auto bar = [&bars](size_t c) { return std::find(bars.begin(), bars.end(), c) != bars.end(); };
  std::vector<size_t> width;
  for (const auto& r : rows)
    for (size_t c = 0; c < r.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], r[c].size());
    }
  std::ostringstream out;
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t c = 0; c < rows[i].size(); ++c) {
      if (c > 0) out << (bar(c) ? " | " : "  ");
      out << rows[i][c] << std::string(width[c] - rows[i][c].size(), ' ');
    }
    out << "\n";
    if (i == 0) {
      size_t total = 0;
      for (size_t c = 0; c < width.size(); ++c) total += width[c] + (c == 0 ? 0 : (bar(c) ? 3 : 2));
      out << std::string(total, '-') << "\n";
    }
  }
  return out.str();
}

}  // namespace

double MetricsReport::IMinFde6All() const {
  return labels_available() ? interacting_all.MinFde() : kNaN;
}
double MetricsReport::IMinFde6Strong() const {
  return labels_available() ? interacting_strong.MinFde() : kNaN;
}
double MetricsReport::NiMinFde6() const {
  return labels_available() ? non_interactive.MinFde() : kNaN;
}

MetricsReport AggregateMetrics(std::vector<SceneMetrics> per_scene,
                               const SceneMetricsOptions& options) {
  MetricsReport r;
  r.miss_threshold = options.miss_threshold;
  r.cam_distance = options.cam_distance;
  for (const SceneMetrics& s : per_scene) {
    ++r.scenes;
    r.agents += s.num_agents;
    r.cam_agents += s.num_cam_agents;
    r.cam_pair_steps += s.cam_pair_steps;
    if (!s.target_k6.evaluated) ++r.targets_unevaluated;
    AddScene(s, &r.all);
    AddSceneClasses(s.per_class, s.target_class, s.target_k1, s.target_k6, &r.per_class);
    if (!s.labels_available) continue;
    ++r.labeled_scenes;
    if (!s.interactive) {
      ++r.non_interactive_scenes;
      if (s.target_k6.evaluated) r.non_interactive.Add(s.target_k6);
      continue;
    }
    ++r.interactive_scenes;
    AddScene(s, &r.curated);
    AddSceneClasses(s.per_class, s.target_class, s.target_k1, s.target_k6, &r.per_class_curated);
    for (const InteractingAgentMetrics& j : s.interacting) {
      ++r.interacting_pairs;
      if (!j.weak) ++r.strong_pairs;
      if (!j.k6.evaluated) {
        ++r.interacting_unevaluated;
        continue;
      }
      r.interacting_all.Add(j.k6);
      if (!j.weak) r.interacting_strong.Add(j.k6);
    }
  }
  r.per_scene = std::move(per_scene);
  return r;
}

std::string FormatMetricsTables(const std::vector<MetricsTableRow>& rows, int baseline_row) {
  CHECK(baseline_row < static_cast<int>(rows.size()));
  const MetricsReport* base = baseline_row >= 0 ? rows[baseline_row].report : nullptr;
  std::ostringstream out;

  std::vector<std::vector<std::string>> t1 = {
      {"Model", "A2A", "Pretext Task", "minFDE_1", "minFDE_6", "MR_6 (%)", "Improvement minFDE_6"}};
  std::vector<std::vector<std::string>> t2 = {{"Model", "A2A", "Pretext Task", "i-minFDE_6 All",
                                               "i-minFDE_6 Strong", "ni-minFDE_6", "CAM_6"}};
  std::vector<std::vector<std::string>> t3 = {{"Model", "A2A", "Pretext Task", "minADE_1",
                                               "minFDE_1", "MR_1 (%)", "minADE_6", "minFDE_6",
                                               "MR_6 (%)", "brier-minFDE_6", "CAM_1", "CAM_6"}};
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    const MetricsTableRow& row = rows[i];
    CHECK(row.report != nullptr);
    const MetricsReport& r = *row.report;
    const bool is_base = base == nullptr || i == baseline_row;
    auto with_gain = [&](double v, double b) {
      return is_base || !std::isfinite(v) ? Fixed(v) : Fixed(v) + " (" + Improvement(v, b) + ")";
    };
    t1.push_back({row.model, row.a2a, row.pretext, Fixed(r.curated.k1.MinFde()),
                  Fixed(r.curated.k6.MinFde()), Fixed(100.0 * r.curated.k6.MissRate()),
                  is_base ? "-" : Improvement(r.curated.k6.MinFde(), base->curated.k6.MinFde())});
    t2.push_back({row.model, row.a2a, row.pretext,
                  with_gain(r.IMinFde6All(), base ? base->IMinFde6All() : kNaN),
                  with_gain(r.IMinFde6Strong(), base ? base->IMinFde6Strong() : kNaN),
                  Fixed(r.NiMinFde6()),
                  with_gain(r.curated.Cam6(), base ? base->curated.Cam6() : kNaN)});
    t3.push_back({row.model, row.a2a, row.pretext, Fixed(r.all.k1.MinAde()),
                  Fixed(r.all.k1.MinFde()), Fixed(100.0 * r.all.k1.MissRate()),
                  Fixed(r.all.k6.MinAde()), Fixed(r.all.k6.MinFde()),
                  Fixed(100.0 * r.all.k6.MissRate()), Fixed(r.all.k6.BrierMinFde()),
                  Fixed(r.all.Cam1()), Fixed(r.all.Cam6())});
  }
  const MetricsReport& first = *rows.front().report;
  out << "Table I: target agent, curated interactive set (" << first.curated.scenes
      << " scenes; miss > " << Fixed(first.miss_threshold, 1) << " m)\n"
      << Table(t1) << "\n";
  out << "Table II: interacting agents (" << first.interacting_pairs << " pairs, "
      << first.strong_pairs << " strong), non-interactive set (" << first.non_interactive_scenes
      << " scenes), CAM_6 on the curated set (d_CAM " << Fixed(first.cam_distance, 1) << " m)\n"
      << Table(t2) << "\n";
  out << "All evaluated scenes (" << first.scenes << " scenes, " << first.agents << " agents)\n"
      << Table(t3);
  if (!first.labels_available())
    out << "(no interaction labels: the curated set and i-/ni-minFDE_6 are unavailable)\n";
  for (const auto& row : rows) {
    const TargetSetMetrics& all = row.report->all;
    if (all.scenes > 0 && all.min_target_modes < 6) {
      out << "(" << row.model << ": targets have " << all.min_target_modes;
      if (all.max_target_modes != all.min_target_modes) out << "-" << all.max_target_modes;
      out << " predicted modes, fewer than 6: every \"_6\" figure is over those modes)\n";
    }
    if (all.scenes > 0 && all.cam_scenes == 0) {
      out << "(" << row.model << ": no scene has two agents with predictions and ground truth: "
          << "CAM is not available)\n";
    }
  }
  return out.str();
}

std::string FormatPerClassTable(const MetricsReport& r) {
  std::vector<std::vector<std::string>> t = {
      {"Class", "Set", "Agents", "minADE_1", "minFDE_1", "minADE_6", "minFDE_6", "MR_6 (%)",
       "Targets", "minADE_1", "minFDE_1", "minADE_6", "minFDE_6", "MR_6 (%)"}};
  int64_t partial = 0, unevaluated = 0;
  auto add_rows = [&](const PerClassMetrics& classes, const char* set, bool count) {
    for (const auto& [cls, c] : classes) {
      if (c.agents() == 0) continue;
      if (count) partial += c.partial_future, unevaluated += c.unevaluated;
      t.push_back({io::AgentClassName(cls), set, std::to_string(c.k6.count()), Fixed(c.k1.MinAde()),
                   Fixed(c.k1.MinFde()), Fixed(c.k6.MinAde()), Fixed(c.k6.MinFde()),
                   Fixed(100.0 * c.k6.MissRate()), std::to_string(c.target_k6.count()),
                   Fixed(c.target_k1.MinAde()), Fixed(c.target_k1.MinFde()),
                   Fixed(c.target_k6.MinAde()), Fixed(c.target_k6.MinFde()),
                   Fixed(100.0 * c.target_k6.MissRate())});
    }
  };
  add_rows(r.per_class, "all", true);
  if (r.labels_available()) add_rows(r.per_class_curated, "curated", false);
  std::ostringstream out;
  out << "Per agent class: every agent with predictions and ground truth | the target agents ("
      << r.scenes << " scenes, " << r.curated.scenes
      << " curated; agents with a partial future, scored at their last valid step: " << partial
      << "; without ground truth, left out: " << unevaluated << ")\n";
  if (t.size() == 1) {
    out << "(no agents)\n";
    return out.str();
  }
  out << Table(t, {1, 2, 8});
  return out.str();
}

nlohmann::json SceneMetricsJson(const SceneMetrics& s) {
  nlohmann::json j;
  j["scene"] = s.name;
  j["labels_available"] = s.labels_available;
  j["interactive"] = s.labels_available ? nlohmann::json(s.interactive) : nlohmann::json();
  j["agents"] = s.num_agents;
  j["cam_agents"] = s.num_cam_agents;
  j["target"] = s.target_track;
  j["target_1"] = DisplacementJson(s.target_k1);
  j["target_6"] = DisplacementJson(s.target_k6);
  nlohmann::json pairs = nlohmann::json::array();
  for (const InteractingAgentMetrics& a : s.interacting) {
    nlohmann::json p;
    p["track"] = a.track_id;
    p["weak"] = a.weak;
    p["minFDE_6"] = a.k6.evaluated ? nlohmann::json(a.k6.fde) : nlohmann::json();
    pairs.push_back(p);
  }
  j["interacting"] = pairs;
  j["target_class"] = io::AgentClassName(s.target_class);
  nlohmann::json classes = nlohmann::json::object();
  for (const SceneClassMetrics& c : s.per_class) {
    nlohmann::json e = ClassDisplacementJson(c.k1, c.k6);
    e["unevaluated"] = c.unevaluated;
    e["partial_future"] = c.partial_future;
    classes[io::AgentClassName(c.agent_class)] = std::move(e);
  }
  j["per_class"] = std::move(classes);
  j["CAM_1_events"] = s.cam_1;
  j["CAM_6_events"] = s.cam_6;
  if (s.box_cam_1 >= 0) j["box_CAM_1_events"] = s.box_cam_1;
  if (s.box_cam_6 >= 0) j["box_CAM_6_events"] = s.box_cam_6;
  return j;
}

nlohmann::json MetricsReportJson(const MetricsReport& r, const MetricsJsonOptions& options) {
  nlohmann::json j;
  TargetKeys(r.all, &j);
  j["i_minFDE_6_all"] = Number(r.IMinFde6All());
  j["i_minFDE_6_strong"] = Number(r.IMinFde6Strong());
  j["ni_minFDE_6"] = Number(r.NiMinFde6());
  nlohmann::json curated;
  if (r.labels_available()) {
    TargetKeys(r.curated, &curated);
  } else {
    for (const char* key :
         {"minADE_1", "minFDE_1", "MR_1", "minADE_6", "minFDE_6", "MR_6", "brier_minFDE_6",
          "brier_minFDE_1", "p_minFDE_6", "p_MR_6", "CAM_1", "CAM_6"})
      curated[key] = nullptr;
  }
  curated["scenes"] = r.curated.scenes;
  curated["per_class"] = PerClassJson(r.per_class_curated);
  j["curated"] = curated;
  j["per_class"] = PerClassJson(r.per_class);
  j["labels_available"] = r.labels_available();
  nlohmann::json counts;
  counts["scenes"] = r.scenes;
  counts["labeled_scenes"] = r.labeled_scenes;
  counts["interactive_scenes"] = r.interactive_scenes;
  counts["non_interactive_scenes"] = r.non_interactive_scenes;
  counts["agents"] = r.agents;
  counts["cam_agents"] = r.cam_agents;
  counts["cam_pair_steps"] = r.cam_pair_steps;
  counts["targets_evaluated"] = r.all.k6.count();
  counts["targets_unevaluated"] = r.targets_unevaluated;
  counts["pairs"] = r.interacting_pairs;
  counts["strong_pairs"] = r.strong_pairs;
  counts["pairs_unevaluated"] = r.interacting_unevaluated;
  counts["CAM_1_events"] = r.all.cam_1_events;
  counts["CAM_6_events"] = r.all.cam_6_events;
  j["counts"] = counts;
  nlohmann::json opts;
  opts["miss_threshold"] = r.miss_threshold;
  opts["cam_distance"] = r.cam_distance;
  j["options"] = opts;
  if (options.include_scenes) {
    nlohmann::json scenes = nlohmann::json::array();
    for (const SceneMetrics& s : r.per_scene) scenes.push_back(SceneMetricsJson(s));
    j["scenes"] = scenes;
  }
  return j;
}

bool WriteMetricsJson(const MetricsReport& report, const std::string& path,
                      const MetricsJsonOptions& options, std::string* error) {
  return io::WriteFileAtomically(path, MetricsReportJson(report, options).dump(2) + "\n", error);
}

}  // namespace ssli::metrics
