// One `ssli eval` run over a dataset cache (SPEC §7): predictions
// for the cache's scenes go in, scene by scene; every SPEC §7 metric comes
// out, as the paper's Tables I and II, DIR/metrics.json, optionally
// DIR/predictions.csv (the predictions written back in city coordinates) and
// the Argoverse competition HDF5 file of the targets.
//
// Predictions enter by TRACK_ID, per scene (metrics/predictions_csv.h's
// TrackPrediction, city coordinates). The cache gives each scene's actor
// rows, ground truth and interaction labels (metrics/eval_cache_forecast.h
// states how missing predictions count). A predicted track that is not one
// of the scene's actor rows (a track the SPEC §1 actor rule drops: outside
// the 100 m box or not observed at step 19) is ignored and counted.
//
// Two ways in:
//   - a model (study/eval_model.h) streams its forecasts through AddScenes;
//   - EvaluatePredictionsOnCache scores an existing predictions.csv
//     (scenes of the cache without a prediction for their target are
//     skipped and counted; scenes of the file not in the cache are counted).
//
//   ssli::metrics::EvalOptions options;
//   options.cache_path = "out/val_labels/dataset.cache";
//   options.out_dir = "out/eval";
//   ssli::metrics::CacheEvaluation evaluation;
//   if (!evaluation.Open(options, &error)) ...
//   evaluation.AddScenes({{record, tracks}, ...}, &error);   // any number of calls
//   ssli::metrics::EvalSummary summary;
//   if (!evaluation.Finish(&summary, &error)) ...
//   std::cout << summary.tables << summary.BriefReport();
//
// metrics.json is MetricsReportJson (metrics/metrics_report.h: the SPEC §7
// keys at the top level, "curated", "per_class", "counts", optionally
// "scenes") plus
// "eval": the run's own counts (scenes skipped and why, unpredicted actors
// and pairs, ignored tracks, unknown scenes, seconds).
//
// Results do not depend on the thread count: scenes are scored in parallel
// but collected (and written) in the order given.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "io/dataset_cache.h"
#include "io/output_lock.h"
#include "io/progress.h"
#include "metrics/eval_cache_forecast.h"
#include "metrics/eval_predictions_stream.h"
#include "metrics/metrics_report.h"
#include "metrics/predictions_csv.h"
#include "metrics/scene_metrics.h"

namespace ssli::metrics {

struct EvalOptions {
  std::string cache_path;  // dataset cache (`ssli label` output for the interactive metrics)
  std::string out_dir;     // created if missing
  // Worker threads scoring scenes (>= 1).
  int threads = 2;
  // Write out_dir/predictions.csv from the predictions given (the model path;
  // scoring a predictions file does not copy it).
  bool write_predictions = true;
  // Write out_dir/argoverse_forecasting.h5 (targets only; scene names must be
  // integers, the Argoverse sequence ids).
  bool write_h5 = false;
  // Per-scene values in metrics.json ("scenes"), so any aggregate can be
  // traced back to its scenes.
  bool per_scene_json = true;
  bool progress = true;                           // progress line on stderr
  double miss_threshold = kDefaultMissThreshold;  // MR (SPEC §7)
  double cam_distance = kDefaultCamDistance;      // d_CAM (SPEC §7)
  // What is evaluated, for metrics.json: e.g. "model runs/base/best.ckpt".
  std::string source;
  // What a model ran on, for metrics.json ("eval": "isa"): nets::DescribeIsa()
  // (CPU, instruction sets, precision); empty for predictions files.
  std::string isa;
  // The row of the printed tables (MetricsTableRow): model, A2A, pretext.
  std::string table_model = "predictions";
  std::string table_a2a = "-";
  std::string table_pretext = "-";

  bool IsValid(std::string* error) const;
};

// The predicted tracks of one cache record.
struct RecordPredictions {
  int64_t record = 0;                   // index in the cache
  std::vector<TrackPrediction> tracks;  // any order; scene names are not consulted
};

struct EvalSummary {
  MetricsReport report;
  int64_t cache_scenes = 0;    // records of the cache
  int64_t scenes_given = 0;    // records predictions were given for
  int64_t scenes_skipped = 0;  // of which not scored (target without prediction)
  // Of scenes_given, observation-only ones (test split): predicted (into
  // predictions.csv and the HDF5 file) but not scored, as every SPEC §7
  // metric needs the future they lack.
  int64_t observation_only_scenes = 0;
  std::vector<std::string> skipped;  // their reasons, in record order
  int64_t actors_unpredicted = 0;    // non-target actor rows without prediction (out of CAM)
  int64_t pairs_unpredicted = 0;     // of which interacting agents (out of i-minFDE_6)
  int64_t tracks_ignored = 0;        // predicted tracks that are not actor rows
  int64_t unknown_scenes = 0;        // predictions-file scenes the cache lacks
  double seconds = 0.0;              // wall time from Open to Finish
  // Thread-seconds (summed over threads): reading and scoring scenes and
  // formatting their rows; running the network (AddPredictSeconds).
  double scoring_seconds = 0.0;
  double predict_seconds = 0.0;
  // Floating-point work of the network's matrix products (its dominant
  // cost), 0 when no network ran; with predict_seconds it gives the GEMM
  // rate reached, to compare with the machine's (bench/README.md).
  double network_gemm_gflop = 0.0;
  std::string tables;                // FormatMetricsTables of the report
  std::string per_class_table;       // FormatPerClassTable of the report
  std::vector<std::string> written;  // files written

  // Counts, skipped / missing predictions, speed and the files written.
  std::string BriefReport() const;
};

// One scene scored but not yet appended (CacheEvaluation::ScoreScenes, then
// CommitScenes). Reusable: CommitScenes keeps csv_rows' capacity, so a
// caller scoring round after round into the same vector allocates once.
struct ScoredScene {
  int64_t record = -1;
  std::string error;  // a fatal problem, reported by CommitScenes
  std::string scene;  // the cache's name of the record
  CachedSceneEvaluation evaluation;
  int tracks_ignored = 0;
  std::string csv_rows;                   // EvalOptions::write_predictions
  std::optional<TrackPrediction> target;  // EvalOptions::write_h5, predicted targets
  bool observation_only = false;          // predicted, not scored (no future)
  double seconds = 0.0;                   // time taken to score it
};

class CacheEvaluation {
 public:
  CacheEvaluation();
  ~CacheEvaluation();
  CacheEvaluation(const CacheEvaluation&) = delete;
  CacheEvaluation& operator=(const CacheEvaluation&) = delete;

  // Validates the options, opens the cache, creates out_dir and starts
  // predictions.csv (the progress line counts up to the cache's size).
  bool Open(const EvalOptions& options, std::string* error);
  const io::DatasetCacheReader& cache() const { return cache_; }
  const EvalOptions& options() const { return options_; }

  // Scores the scenes (in parallel) and appends them in the order given:
  // ScoreScenes with options().threads, then CommitScenes.
  bool AddScenes(const std::vector<RecordPredictions>& scenes, std::string* error);

  // The same for records whose predictions are looked up by the scene name
  // the cache gives them (a record without an entry has no prediction).
  using PredictionsByScene = std::unordered_map<std::string, std::vector<TrackPrediction>>;
  bool AddRecords(const std::vector<int64_t>& records, const PredictionsByScene& by_scene,
                  std::string* error);

  // The two halves of AddScenes, for callers that score on their own
  // threads. ScoreScenes is thread-safe (several threads may score at once,
  // into different vectors) and uses `threads` threads itself; it resizes
  // *scored to one entry per scene. CommitScenes appends them (metrics,
  // predictions.csv rows) and must be called in the order the scenes are to
  // appear, one call at a time. It is false with the message of the first
  // scene that had a problem (an unreadable record or one outside the
  // cache, a track given twice, invalid predictions), for a record given
  // twice, or a write failure.
  void ScoreScenes(const std::vector<RecordPredictions>& scenes, int threads,
                   std::vector<ScoredScene>* scored) const;
  bool CommitScenes(std::vector<ScoredScene>* scored, std::string* error);

  // Adds thread-seconds spent running a network (EvalSummary::predict_seconds).
  void AddPredictSeconds(double seconds) { summary_.predict_seconds += seconds; }
  // Sets EvalSummary::network_gemm_gflop.
  void SetNetworkGemmGflop(double gflop) { summary_.network_gemm_gflop = gflop; }
  // Whether a scene of that name was among the records committed so far.
  bool HasScene(const std::string& name) const { return scene_names_.count(name) > 0; }
  // Counts a predictions-file scene the cache does not have.
  void CountUnknownScene() { ++summary_.unknown_scenes; }

  // Aggregates, writes metrics.json (and the HDF5 file), commits
  // predictions.csv and fills *summary. Call once, after the last commit.
  bool Finish(EvalSummary* summary, std::string* error);

 private:
  // Scores records[i] with the tracks tracks_of(i, scene name) (null: none).
  using TracksOf = std::function<const std::vector<TrackPrediction>*(size_t, const std::string&)>;
  void Score(const std::vector<int64_t>& records, const TracksOf& tracks_of, int threads,
             std::vector<ScoredScene>* scored) const;
  void ScoreOne(int64_t record, size_t index, const TracksOf& tracks_of, ScoredScene* scored) const;
  bool CommitOne(ScoredScene* scored, std::string* error);

  EvalOptions options_;
  SceneMetricsOptions metrics_options_;
  io::DatasetCacheReader cache_;
  std::vector<bool> seen_;  // per record: committed already
  std::unordered_set<std::string> scene_names_;
  std::vector<SceneMetrics> per_scene_;
  std::map<std::string, std::string> target_track_;  // scene -> AGENT track (HDF5)
  std::vector<TrackPrediction> targets_;             // the targets' predictions (HDF5)
  EvalSummary summary_;
  PredictionsCsvStream csv_;
  io::OutputLock out_lock_;          // out_dir, held while open
  std::vector<ScoredScene> scored_;  // AddScenes / AddRecords' reused round
  std::unique_ptr<io::ProgressLine> progress_;
  bool open_ = false;
};

struct EvalPredictionsOptions {
  EvalOptions eval;              // write_predictions is ignored (false)
  std::string predictions_path;  // predictions.csv

  bool IsValid(std::string* error) const;
};

// Reads the predictions file, scores every record of the cache against it
// and finishes (metrics.json, optionally the HDF5 file). False only for
// fatal problems: options, an unreadable or malformed predictions file or
// cache, an output that cannot be written.
bool EvaluatePredictionsOnCache(const EvalPredictionsOptions& options, EvalSummary* summary,
                                std::string* error);

}  // namespace ssli::metrics
