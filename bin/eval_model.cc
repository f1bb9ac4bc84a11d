#include "bin/eval_model.h"

#include <filesystem>
#include <utility>
#include <vector>

#include "nets/kernels/kernels.h"
#include "nets/net_config.h"
#include "solver/predict.h"

namespace ssli {

namespace {

// Scenes predicted before they are scored together (in parallel).
constexpr size_t kScenesPerRound = 64;

// The tracks of one forecast, in actor-row order.
RecordPredictions ToRecordPredictions(solver::ScenePrediction&& scene) {
  RecordPredictions out;
  out.record = scene.record;
  out.tracks.reserve(scene.actors.size());
  for (solver::PredictedActor& actor : scene.actors) {
    TrackPrediction t;
    t.scene = scene.name;
    t.track = std::move(actor.track_id);
    t.modes = std::move(actor.modes);  // CityTrajectory is FutureXY
    t.probabilities = std::move(actor.probabilities);
    out.tracks.push_back(std::move(t));
  }
  return out;
}

// The table columns of the network: A2A yes / no, its pretext heads.
void DescribeNet(const nets::NetConfig& config, EvalOptions* eval) {
  eval->table_a2a = config.use_a2a ? "yes" : "no";
  std::string pretext;
  for (int t = 0; t < nets::kNumPretextTasks; ++t) {
    if (!config.pretext[t]) continue;
    if (!pretext.empty()) pretext += "+";
    pretext += nets::PretextTaskName(static_cast<nets::PretextTask>(t));
  }
  eval->table_pretext = pretext.empty() ? "-" : pretext;
}

}  // namespace

bool EvalModelOptions::IsValid(std::string* error) const {
  if (checkpoint_path.empty()) {
    if (error) *error = "EvalModelOptions: a checkpoint is required";
    return false;
  }
  if (batch_size < 1) {
    if (error) *error = "EvalModelOptions: batch_size must be >= 1";
    return false;
  }
  return eval.IsValid(error);
}

bool EvaluateModelOnCache(const EvalModelOptions& options, EvalSummary* summary,
                          std::string* error) {
  if (!options.IsValid(error)) return false;
  solver::TrainedNet trained;
  if (!solver::LoadTrainedNet(options.checkpoint_path, &trained, error)) return false;

  EvalOptions eval = options.eval;
  if (eval.source.empty()) eval.source = "model " + options.checkpoint_path;
  eval.table_model = std::filesystem::path(options.checkpoint_path).stem().string();
  DescribeNet(trained.net->config(), &eval);
  CacheEvaluation evaluation;
  if (!evaluation.Open(eval, error)) return false;

  nets::kernels::SetNumThreads(eval.threads);
  std::vector<RecordPredictions> pending;
  auto sink = [&](solver::ScenePrediction&& scene, std::string* sink_error) {
    pending.push_back(ToRecordPredictions(std::move(scene)));
    if (pending.size() < kScenesPerRound) return true;
    const bool ok = evaluation.AddScenes(pending, sink_error);
    pending.clear();
    return ok;
  };
  solver::PredictOptions predict;
  predict.batch_size = options.batch_size;
  if (!solver::PredictScenes(*trained.net, *trained.parameters, evaluation.cache(), predict, sink,
                             error))
    return false;
  if (!pending.empty() && !evaluation.AddScenes(pending, error)) return false;
  return evaluation.Finish(summary, error);
}

}  // namespace ssli
