// Aggregates of per-scene metrics (SPEC §7) over a set of evaluated scenes,
// the metric table in the layout of the paper's Tables I and II, and
// `metrics.json`.
//
// Sets: the target metrics and CAM over all evaluated scenes and over the
// curated set (interactive scenes); i-minFDE_6 over the interacting agents
// of interactive scenes (all, and strong = TI not weak); ni-minFDE_6 over the
// targets of non-interactive scenes. Interaction metrics use the scenes that
// have labels; with none they are unavailable (NaN here, null in JSON).
// CAM_K of a set = its CAM_K events / its scene count. MR is a fraction here
// and in JSON (as argoverse-api), a percentage in the table (as the paper).
// Per agent class (metrics/agent_class_metrics.h, beyond the paper): the
// displacement metrics of every agent and of the targets of each class,
// over all scenes and over the curated set.
//
//   std::vector<ssli::metrics::SceneMetrics> per_scene = ...;   // EvaluateScene each
//   ssli::metrics::MetricsReport report = ssli::metrics::AggregateMetrics(std::move(per_scene));
//   std::cout << ssli::metrics::FormatMetricsTables({{"baseline", "yes", "-", &report}});
//   std::cout << ssli::metrics::FormatPerClassTable(report);
//   if (!ssli::metrics::WriteMetricsJson(report, dir + "/metrics.json", {}, &error)) ...
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/agent_class_metrics.h"
#include "metrics/displacement.h"
#include "metrics/scene_metrics.h"

namespace ssli::metrics {

// The target metrics and CAM of one set of scenes.
struct TargetSetMetrics {
  int scenes = 0;            // S
  DisplacementMeans k1, k6;  // targets with a valid ground-truth step
  int64_t cam_1_events = 0, cam_6_events = 0;
  int64_t box_cam_1_events = 0, box_cam_6_events = 0;
  bool box_cam = false;  // every scene of the set has the box variant
  // Scenes where CAM can happen at all: >= 2 agents with predictions and
  // ground truth. With none, CAM is "not available" (NaN, JSON null), not 0.
  int cam_scenes = 0;
  // Fewest and most modes predicted for a target of the set (0 if none):
  // with fewer than 6, the "_6" metrics are over those modes, and the
  // report says so.
  int min_target_modes = 0, max_target_modes = 0;

  double Cam1() const { return PerScene(cam_1_events); }
  double Cam6() const { return PerScene(cam_6_events); }
  double BoxCam1() const { return box_cam ? PerScene(box_cam_1_events) : kNaN; }
  double BoxCam6() const { return box_cam ? PerScene(box_cam_6_events) : kNaN; }

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double PerScene(int64_t events) const {
    return scenes > 0 && cam_scenes > 0 ? static_cast<double>(events) / scenes : kNaN;
  }
};

struct MetricsReport {
  TargetSetMetrics all;                  // every evaluated scene
  TargetSetMetrics curated;              // interactive scenes (labeled ones)
  DisplacementMeans interacting_all;     // i-minFDE_6 all-interactive = MinFde()
  DisplacementMeans interacting_strong;  // i-minFDE_6 strong-interactive
  DisplacementMeans non_interactive;     // ni-minFDE_6 = MinFde()
  PerClassMetrics per_class;             // every evaluated scene, by agent class
  PerClassMetrics per_class_curated;     // the curated set, by agent class
  // Counts.
  int scenes = 0;
  int labeled_scenes = 0;
  int interactive_scenes = 0;
  int non_interactive_scenes = 0;
  int64_t agents = 0;                   // agents with predictions
  int64_t cam_agents = 0;               // of which with ground truth (take part in CAM)
  int64_t cam_pair_steps = 0;           // (step, pair) combinations CAM examined
  int targets_unevaluated = 0;          // targets without valid ground truth
  int64_t interacting_pairs = 0;        // (T, j) pairs of interactive scenes
  int64_t strong_pairs = 0;             // of which TI not weak
  int64_t interacting_unevaluated = 0;  // interacting agents without valid ground truth
  double miss_threshold = kDefaultMissThreshold;
  double cam_distance = kDefaultCamDistance;
  std::vector<SceneMetrics> per_scene;  // in the order given

  bool labels_available() const { return labeled_scenes > 0; }
  double IMinFde6All() const;  // NaN without labels or pairs
  double IMinFde6Strong() const;
  double NiMinFde6() const;
};

// Sums the scenes (every SceneMetrics must come from EvaluateScene with the
// same options, given here for the report).
MetricsReport AggregateMetrics(std::vector<SceneMetrics> per_scene,
                               const SceneMetricsOptions& options = SceneMetricsOptions());

// One row of the tables.
struct MetricsTableRow {
  std::string model;          // e.g. "Baseline"
  std::string a2a = "yes";    // the A2A column
  std::string pretext = "-";  // the Pretext Task column
  const MetricsReport* report = nullptr;
};

// Table I (target agent, curated set: minFDE_1, minFDE_6, MR_6 %, and the
// minFDE_6 improvement over the baseline row), Table II (i-minFDE_6
// all / strong, ni-minFDE_6, CAM_6, improvements in parentheses) and a table
// of the target metrics over all evaluated scenes. baseline_row = -1: no
// improvement columns.
std::string FormatMetricsTables(const std::vector<MetricsTableRow>& rows, int baseline_row = -1);

// The per-agent-class table: one row per class and set (all scenes, then
// the curated set when labels exist), classes without agents omitted;
// count, minADE_1, minFDE_1, minADE_6, minFDE_6, MR_6 % of every agent of
// the class, then of its target agents.
std::string FormatPerClassTable(const MetricsReport& report);

struct MetricsJsonOptions {
  bool include_scenes = false;  // add the "scenes" array of per-scene values
};

// The metrics.json document: the keys minADE_1, minFDE_1, MR_1, minADE_6,
// minFDE_6, MR_6, brier_minFDE_6, i_minFDE_6_all, i_minFDE_6_strong,
// ni_minFDE_6, CAM_1, CAM_6 at the top level (all scenes; also p_minFDE_6,
// p_MR_6, brier_minFDE_1 and box_CAM_1 / box_CAM_6 when computed), the
// target metrics and CAM again under "curated", "counts" and "options".
// "per_class" (and "curated"."per_class", {} without labels) maps each
// AgentClassName with agents to
//   {"agents":  {"count", "minADE_1", "minFDE_1", "minADE_6", "minFDE_6", "MR_6"},
//    "targets": {the same over the class's target agents},
//    "unevaluated": predicted agents without valid ground truth (in no mean),
//    "partial_future": counted agents with fewer valid steps than the horizon}.
// Unavailable values are null.
nlohmann::json MetricsReportJson(const MetricsReport& report, const MetricsJsonOptions& options);

// Per-scene values as JSON (one object per scene, the "scenes" array).
nlohmann::json SceneMetricsJson(const SceneMetrics& scene);

// Writes MetricsReportJson atomically (2-space indent).
bool WriteMetricsJson(const MetricsReport& report, const std::string& path,
                      const MetricsJsonOptions& options, std::string* error);

}  // namespace ssli::metrics
