#include "metrics/eval_run.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/output_files.h"
#include "metrics/argoverse_h5.h"
#include "metrics/av2_metric_set.h"

namespace ssli::metrics {

namespace {

constexpr char kMetricsFile[] = "metrics.json";
constexpr char kPredictionsFile[] = "predictions.csv";
constexpr char kH5File[] = "argoverse_forecasting.h5";
constexpr char kObservationOnlyNote[] =
    "no future (test split), so every metric (minADE, minFDE, MR, brier-minFDE, i-/ni-minFDE, "
    "CAM) is skipped for them; their targets are in predictions.csv and the HDF5 file";
// Records scored per parallel round when reading a predictions file.
constexpr size_t kRecordsPerRound = 256;
// Skip reasons printed by BriefReport (all of them are in metrics.json).
constexpr size_t kReasonsShown = 5;

std::string JoinPath(const std::string& dir, const char* file) {
  return (std::filesystem::path(dir) / file).string();
}

}  // namespace

bool EvalOptions::IsValid(std::string* error) const {
  std::string problem;
  if (cache_path.empty())
    problem = "a dataset cache is required";
  else if (out_dir.empty())
    problem = "an output directory is required";
  else if (threads < 1)
    problem = "threads = " + std::to_string(threads) + ": must be >= 1";
  if (!problem.empty()) {
    if (error) *error = "EvalOptions: " + problem;
    return false;
  }
  SceneMetricsOptions m;
  m.miss_threshold = miss_threshold;
  m.cam_distance = cam_distance;
  return m.IsValid(error);
}

bool EvalPredictionsOptions::IsValid(std::string* error) const {
  if (predictions_path.empty()) {
    if (error) *error = "EvalPredictionsOptions: a predictions file is required";
    return false;
  }
  return eval.IsValid(error);
}

CacheEvaluation::CacheEvaluation() = default;
CacheEvaluation::~CacheEvaluation() = default;

bool CacheEvaluation::Open(const EvalOptions& options, std::string* error) {
  CHECK(!open_) << "CacheEvaluation opened twice";
  if (!options.IsValid(error)) return false;
  options_ = options;
  metrics_options_.miss_threshold = options.miss_threshold;
  metrics_options_.cam_distance = options.cam_distance;
  if (!cache_.Open(options.cache_path, error)) return false;
  // The metrics follow the cache's horizon (io/horizon.h): 3 s for
  // Argoverse v1.1, 6 s for Argoverse 2.
  metrics_options_.horizon = metrics_options_.future_steps = cache_.horizon().future_steps;
  if (options.write_h5 && cache_.horizon() != io::kArgoverse1Horizon) {
    if (error)
      *error = options.cache_path + ": --h5 writes the Argoverse v1.1 competition file (30 " +
               "future steps); this cache's scenes have horizon " + cache_.horizon().Name() +
               " (Argoverse 2's leaderboard takes a parquet submission, which ssli does not write)";
    return false;
  }
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) {
    if (error) *error = options.out_dir + ": cannot create directory: " + ec.message();
    return false;
  }
  std::string lock_error;
  if (!out_lock_.Acquire(options.out_dir, io::OutputKind::kDirectory, &lock_error)) {
    if (error) *error = lock_error;
    return false;
  }
  if (options.write_predictions && !csv_.Open(JoinPath(options.out_dir, kPredictionsFile), error))
    return false;
  seen_.assign(cache_.size(), false);
  summary_ = EvalSummary();
  summary_.cache_scenes = cache_.size();
  progress_ = std::make_unique<io::ProgressLine>("eval", cache_.size(), "scenes", options.progress);
  open_ = true;
  return true;
}

void CacheEvaluation::ScoreOne(int64_t record, size_t index, const TracksOf& tracks_of,
                               ScoredScene* scored) const {
  const auto start = std::chrono::steady_clock::now();
  // Reset, keeping the row buffer's capacity.
  scored->record = record;
  scored->error.clear();
  scored->scene.clear();
  scored->evaluation = CachedSceneEvaluation();
  scored->tracks_ignored = 0;
  scored->csv_rows.clear();
  scored->target.reset();
  scored->observation_only = false;
  auto done = [&] {
    scored->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  if (record < 0 || record >= cache_.size()) {
    scored->error = cache_.path() + ": record " + std::to_string(record) + " outside its " +
                    std::to_string(cache_.size()) + " scenes";
    return done();
  }
  io::CachedScene cached;
  CachedSceneTruth truth;
  std::string problem;
  if (!cache_.Read(static_cast<int>(record), &cached, &problem)) {
    scored->error = problem;
    return done();
  }
  if (!ReadCachedSceneTruth(cached, &truth, &problem)) {
    scored->error = cache_.path() + ": record " + std::to_string(record) + ": " + problem;
    return done();
  }
  scored->scene = truth.name;
  std::vector<RowPrediction> rows(truth.actors.size());
  if (const std::vector<TrackPrediction>* tracks = tracks_of(index, truth.name)) {
    std::unordered_map<std::string, int> row_of;
    for (int r = 0; r < static_cast<int>(truth.actors.size()); ++r)
      row_of.emplace(truth.actors[r].track_id, r);
    for (const TrackPrediction& t : *tracks) {
      auto it = row_of.find(t.track);
      if (it == row_of.end()) {
        ++scored->tracks_ignored;
        continue;
      }
      RowPrediction& row = rows[it->second];
      if (!row.empty()) {
        scored->error = truth.name + ": track '" + t.track + "' predicted twice";
        return done();
      }
      row.modes = t.modes;
      row.probabilities = t.probabilities;
    }
    if (options_.write_predictions) {
      // Rows carry the cache's scene name (the model path's already do).
      std::vector<TrackPrediction> renamed;
      const bool named = std::all_of(tracks->begin(), tracks->end(), [&](const TrackPrediction& t) {
        return t.scene == truth.name;
      });
      if (!named) {
        renamed = *tracks;
        for (TrackPrediction& t : renamed) t.scene = truth.name;
      }
      if (!AppendPredictionRows(named ? *tracks : renamed, &scored->csv_rows, &problem)) {
        scored->error = problem;
        return done();
      }
    }
  }
  if (options_.write_h5 && !rows[0].empty()) {
    TrackPrediction target;
    target.scene = truth.name;
    target.track = truth.actors[0].track_id;
    target.steps = truth.future_steps;
    target.modes = rows[0].modes;
    target.probabilities = rows[0].probabilities;
    scored->target = std::move(target);
  }
  if (truth.observation_only) {
    scored->observation_only = true;
    return done();
  }
  if (!EvaluateCachedScene(truth, std::move(rows), metrics_options_, &scored->evaluation, &problem))
    scored->error = problem;
  done();
}

void CacheEvaluation::Score(const std::vector<int64_t>& records, const TracksOf& tracks_of,
                            int threads, std::vector<ScoredScene>* scored) const {
  CHECK(open_) << "CacheEvaluation not open";
  CHECK(scored != nullptr);
  scored->resize(records.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < records.size();)
      ScoreOne(records[i], i, tracks_of, &(*scored)[i]);
  };
  const int workers =
      static_cast<int>(std::min<size_t>(static_cast<size_t>(std::max(threads, 1)), records.size()));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

void CacheEvaluation::ScoreScenes(const std::vector<RecordPredictions>& scenes, int threads,
                                  std::vector<ScoredScene>* scored) const {
  std::vector<int64_t> records(scenes.size());
  for (size_t i = 0; i < scenes.size(); ++i) records[i] = scenes[i].record;
  Score(
      records, [&scenes](size_t i, const std::string&) { return &scenes[i].tracks; }, threads,
      scored);
}

bool CacheEvaluation::CommitScenes(std::vector<ScoredScene>* scored, std::string* error) {
  CHECK(open_) << "CacheEvaluation not open";
  for (ScoredScene& s : *scored)
    if (!CommitOne(&s, error)) return false;
  progress_->Update(summary_.scenes_given);
  return true;
}

bool CacheEvaluation::CommitOne(ScoredScene* s, std::string* error) {
  if (!s->error.empty()) {
    if (error) *error = s->error;
    return false;
  }
  if (seen_[s->record]) {
    if (error) *error = cache_.path() + ": record " + std::to_string(s->record) + " given twice";
    return false;
  }
  seen_[s->record] = true;
  ++summary_.scenes_given;
  summary_.scoring_seconds += s->seconds;
  scene_names_.insert(s->scene);
  summary_.tracks_ignored += s->tracks_ignored;
  if (!s->csv_rows.empty() && !csv_.Append(s->csv_rows, error)) return false;
  s->csv_rows.clear();
  if (s->target) {
    target_track_[s->scene] = s->target->track;
    targets_.push_back(std::move(*s->target));
    s->target.reset();
  }
  if (s->observation_only) {
    ++summary_.observation_only_scenes;
    return true;
  }
  CachedSceneEvaluation& e = s->evaluation;
  if (!e.scored) {
    ++summary_.scenes_skipped;
    summary_.skipped.push_back(std::move(e.skip_reason));
    return true;
  }
  summary_.actors_unpredicted += e.actors_unpredicted;
  summary_.pairs_unpredicted += e.pairs_unpredicted;
  per_scene_.push_back(std::move(e.metrics));
  return true;
}

bool CacheEvaluation::AddScenes(const std::vector<RecordPredictions>& scenes, std::string* error) {
  ScoreScenes(scenes, options_.threads, &scored_);
  return CommitScenes(&scored_, error);
}

bool CacheEvaluation::AddRecords(const std::vector<int64_t>& records,
                                 const PredictionsByScene& by_scene, std::string* error) {
  Score(
      records,
      [&by_scene](size_t, const std::string& scene) -> const std::vector<TrackPrediction>* {
        auto it = by_scene.find(scene);
        return it == by_scene.end() ? nullptr : &it->second;
      },
      options_.threads, &scored_);
  return CommitScenes(&scored_, error);
}

bool CacheEvaluation::Finish(EvalSummary* summary, std::string* error) {
  CHECK(open_) << "CacheEvaluation not open";
  CHECK(summary != nullptr);
  open_ = false;
  progress_->Finish(summary_.scenes_given);
  // predictions.csv is committed (fsync, rename) on a thread of its own
  // while this one aggregates the metrics and builds metrics.json: the fsync
  // of a large file mostly waits for the disk (3.6 GB: ~2 s), and so does
  // not hold up the rest (docs/kernels.md, "Where an evaluation's time goes").
  // metrics.json is still written after predictions.csv is in place. A
  // jthread joins when it goes out of scope, also if what follows throws.
  bool csv_committed = true;
  std::string csv_error;
  std::jthread csv_commit;
  if (csv_.is_open()) csv_commit = std::jthread([&] { csv_committed = csv_.Finish(&csv_error); });
  EvalSummary s = std::move(summary_);
  s.report = AggregateMetrics(std::move(per_scene_), metrics_options_);
  s.tables = FormatMetricsTables(
      {{options_.table_model, options_.table_a2a, options_.table_pretext, &s.report}});
  s.per_class_table = FormatPerClassTable(s.report);
  const io::Horizon horizon = cache_.horizon();
  const bool av2_set = horizon != io::kArgoverse1Horizon;
  Av2MetricSet av2;
  if (av2_set) {
    av2 = Av2Metrics(s.report);
    s.tables += "\n" + FormatAv2Table(av2);
  }

  MetricsJsonOptions json_options;
  json_options.include_scenes = options_.per_scene_json;
  nlohmann::json j = MetricsReportJson(s.report, json_options);
  if (av2_set) {
    j["av2"] = Av2MetricsJson(av2);
    j["av2"]["horizon"] = horizon.Name();
  }

  if (csv_commit.joinable()) {
    csv_commit.join();
    if (!csv_committed) {
      if (error) *error = csv_error;
      return false;
    }
    s.written.push_back(JoinPath(options_.out_dir, kPredictionsFile));
  }
  s.seconds = progress_->ElapsedSeconds();
  nlohmann::json run;
  run["source"] = options_.source;
  run["cache"] = options_.cache_path;
  run["cache_scenes"] = s.cache_scenes;
  run["scenes_given"] = s.scenes_given;
  run["scenes_skipped"] = s.scenes_skipped;
  run["observation_only_scenes"] = s.observation_only_scenes;
  if (s.observation_only_scenes > 0) run["observation_only_note"] = kObservationOnlyNote;
  run["skipped"] = s.skipped;
  run["actors_unpredicted"] = s.actors_unpredicted;
  run["pairs_unpredicted"] = s.pairs_unpredicted;
  run["tracks_ignored"] = s.tracks_ignored;
  run["unknown_scenes"] = s.unknown_scenes;
  run["threads"] = options_.threads;
  run["seconds"] = s.seconds;
  run["scoring_seconds"] = s.scoring_seconds;
  run["predict_seconds"] = s.predict_seconds;
  run["network_gemm_gflop"] = s.network_gemm_gflop;
  if (!options_.isa.empty()) run["isa"] = options_.isa;
  j["eval"] = std::move(run);
  const std::string metrics_path = JoinPath(options_.out_dir, kMetricsFile);
  io::RemoveStaleTemporariesIn(options_.out_dir);  // every output of a killed earlier run
  if (!io::WriteFileAtomically(metrics_path, j.dump(2) + "\n", error)) return false;
  s.written.push_back(metrics_path);

  if (options_.write_h5) {
    std::vector<CompetitionForecast> forecasts;
    const std::string h5_path = JoinPath(options_.out_dir, kH5File);
    std::string problem;
    bool ok = CompetitionForecastsFromPredictions(targets_, target_track_, &forecasts, &problem);
    if (!ok) problem = h5_path + ": " + problem;
    ok = ok && WriteArgoverseForecastingH5(forecasts, h5_path, &problem);  // "<path>: ..."
    if (!ok) {
      if (error) *error = problem + " (metrics.json was written)";
      *summary = std::move(s);
      return false;
    }
    s.written.push_back(h5_path);
  }
  *summary = std::move(s);
  return true;
}

std::string EvalSummary::BriefReport() const {
  std::ostringstream out;
  char rate[200];
  if (predict_seconds > 0 && network_gemm_gflop > 0)
    std::snprintf(rate, sizeof rate,
                  "%.2f s, %.0f scenes/s (thread-seconds: network %.2f, scoring %.2f; network "
                  "GEMMs %.1f GFLOP, %.1f GFLOP/s per thread)",
                  seconds, seconds > 0 ? scenes_given / seconds : 0.0, predict_seconds,
                  scoring_seconds, network_gemm_gflop, network_gemm_gflop / predict_seconds);
  else if (predict_seconds > 0)
    std::snprintf(rate, sizeof rate,
                  "%.2f s, %.0f scenes/s (thread-seconds: network %.2f, scoring %.2f)", seconds,
                  seconds > 0 ? scenes_given / seconds : 0.0, predict_seconds, scoring_seconds);
  else
    std::snprintf(rate, sizeof rate, "%.2f s, %.0f scenes/s (scoring %.2f thread-seconds)", seconds,
                  seconds > 0 ? scenes_given / seconds : 0.0, scoring_seconds);
  out << "evaluated " << report.scenes << " of " << cache_scenes << " cached scenes ("
      << report.agents << " agents, " << report.interacting_pairs << " interacting pairs, "
      << report.interactive_scenes << " interactive scenes) in " << rate << "\n";
  if (scenes_skipped > 0) {
    out << "skipped " << scenes_skipped << " scene(s) without a prediction for the target:\n";
    for (size_t i = 0; i < skipped.size() && i < kReasonsShown; ++i)
      out << "  " << skipped[i] << "\n";
    if (skipped.size() > kReasonsShown) out << "  ... (all under eval.skipped in metrics.json)\n";
  }
  if (observation_only_scenes > 0)
    out << observation_only_scenes
        << " observation-only scene(s) predicted but not scored: " << kObservationOnlyNote << "\n";
  if (cache_scenes > scenes_given)
    out << (cache_scenes - scenes_given) << " cached scene(s) not evaluated\n";
  if (actors_unpredicted > 0)
    out << actors_unpredicted << " actor(s) without a prediction, left out of CAM; "
        << pairs_unpredicted << " of them interacting, left out of i-minFDE_6\n";
  if (tracks_ignored > 0)
    out << tracks_ignored << " predicted track(s) are not actors of their cached scene (ignored)\n";
  if (unknown_scenes > 0)
    out << unknown_scenes << " predicted scene(s) are not in the cache (ignored)\n";
  for (const std::string& f : written) out << "wrote " << f << "\n";
  return out.str();
}

bool EvaluatePredictionsOnCache(const EvalPredictionsOptions& options, EvalSummary* summary,
                                std::string* error) {
  CHECK(summary != nullptr);
  if (!options.IsValid(error)) return false;
  // The file's rows have the cache's future steps (read from its header
  // only; an unreadable cache is reported by Open below).
  int future_steps = io::kArgoverse1Horizon.future_steps;
  {
    io::DatasetCacheReader cache;
    std::string ignored;
    if (cache.Open(options.eval.cache_path, &ignored)) future_steps = cache.horizon().future_steps;
  }
  std::vector<TrackPrediction> predictions;
  if (!ReadPredictionsCsv(options.predictions_path, &predictions, error, future_steps))
    return false;
  CacheEvaluation::PredictionsByScene by_scene;
  for (TrackPrediction& p : predictions) by_scene[p.scene].push_back(std::move(p));
  predictions.clear();

  EvalOptions eval = options.eval;
  eval.write_predictions = false;
  if (eval.source.empty()) eval.source = "predictions " + options.predictions_path;
  CacheEvaluation evaluation;
  if (!evaluation.Open(eval, error)) return false;
  const int64_t n = evaluation.cache().size();
  std::vector<int64_t> round;
  for (int64_t first = 0; first < n; first += kRecordsPerRound) {
    round.clear();
    for (int64_t r = first; r < std::min<int64_t>(n, first + kRecordsPerRound); ++r)
      round.push_back(r);
    if (!evaluation.AddRecords(round, by_scene, error)) return false;
  }
  for (const auto& [scene, tracks] : by_scene)
    if (!evaluation.HasScene(scene)) evaluation.CountUnknownScene();
  return evaluation.Finish(summary, error);
}

}  // namespace ssli::metrics
