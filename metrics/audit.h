// The collision/metric audit of a predictions file against ground truth
// read from Argoverse CSV scenes (`ssli audit`, SPEC §7): every metric per
// scene, every counted CAM event (scene, agents, step, predicted and true
// distance) for centre distances and for oriented vehicle footprints side by
// side, the worst N scenes by each metric, SVG pictures of those scenes, and
// the files audit_report.json, metrics.json, summary.txt and report.html.
//
// Scenes are the ones the predictions name: "<data>/<scene>.csv" when
// `data_path` is a directory, or the single scene file `data_path`. Plain
// CSVs carry no interaction labels: the interactive metrics are then
// reported as unavailable, unless `label_scenes` asks for the SPEC §2-§4
// labels to be computed from the CSV and the map (interact/LabelScene);
// audit_report.json then also explains every candidate pair (d_min, its
// steps, oncoming, kept, the target's intent, RG / CD / DM / TI). A scene
// that cannot be read, joined or labeled is listed as skipped with its
// reason, not fatal. Every CAM event is also classed as a queued contact or
// a near-collision by the pair's true relative speed (metrics/cam_contact.h).
// OUT/report.html shows all of it on one page (metrics/html_report.h).
//
//   ssli::metrics::AuditOptions options;
//   options.predictions_path = "out/predictions.csv";
//   options.data_path = "data/val";
//   options.out_dir = "out/audit";
//   ssli::metrics::AuditSummary summary;
//   std::string error;
//   if (!ssli::metrics::RunAudit(options, &summary, &error)) LOG(FATAL) << error;
//   std::cout << summary.BriefReport();
#pragma once

#include <string>
#include <vector>

#include "metrics/metrics_report.h"
#include "metrics/scene_metrics.h"

namespace ssli::metrics {

struct AuditOptions {
  std::string predictions_path;  // predictions.csv
  std::string data_path;         // directory of <scene>.csv, or one scene file
  std::string map_path;          // vector map file or directory; "" = no lanes in pictures
  std::string out_dir;           // created if missing
  int worst_scenes = 10;         // N of the worst-N lists (and pictures)
  bool pictures = true;          // SVGs of the worst scenes
  double miss_threshold = kDefaultMissThreshold;
  double cam_distance = kDefaultCamDistance;
  bool label_scenes = false;  // compute interaction labels with LabelOptions()

  bool IsValid(std::string* error) const;
};

// One scene that could not be audited.
struct SkippedScene {
  std::string scene;
  std::string reason;
};

// A scene and its value under one metric, for the worst-N lists.
struct RankedScene {
  std::string scene;
  double value = 0.0;
};

struct WorstList {
  std::string metric;               // e.g. "minFDE_6", "CAM_6", "box_CAM_6"
  std::vector<RankedScene> scenes;  // descending value, ties by scene name
};

// CAM events by contact kind (metrics/cam_contact.h).
struct ContactCounts {
  int64_t queued = 0;          // true relative speed < kQueuedRelativeSpeed
  int64_t near_collision = 0;  // at least that
  int64_t unknown = 0;         // a true position missing
};

// Events of one kind (centre or box CAM) for one K compared with the other kind.
struct CamComparison {
  int k = 6;
  int64_t centre_events = 0;
  int64_t box_events = 0;
  int64_t both = 0;  // same scene, pair and step in both
  int64_t centre_only = 0;
  int64_t box_only = 0;
  ContactCounts centre_contacts, box_contacts;
};

struct AuditSummary {
  MetricsReport report;
  std::vector<SkippedScene> skipped;
  std::vector<WorstList> worst;
  std::vector<CamComparison> cam_comparison;  // K = 1 and K = 6
  std::vector<std::string> written;           // files written
  std::string BriefReport() const;            // counts, the CAM comparison, the files
};

// The n worst scenes by each metric (minFDE_6, minADE_6, minFDE_1, CAM_6,
// CAM_1, box_CAM_6, i_minFDE_6); CAM lists hold only scenes with events.
std::vector<WorstList> WorstScenes(const std::vector<SceneMetrics>& scenes, int n);
// {"minFDE_6": [{"scene", "value"}, ...], ...}
nlohmann::json WorstScenesJson(const std::vector<WorstList>& lists);

// Reads, scores, writes. False only for fatal problems (options, an
// unreadable predictions file, an output that cannot be written), with the
// message in *error.
bool RunAudit(const AuditOptions& options, AuditSummary* summary, std::string* error);

}  // namespace ssli::metrics
