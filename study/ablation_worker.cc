#include "study/ablation_worker.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/dataset_cache.h"
#include "solver/net_architecture.h"
#include "solver/predict.h"
#include "study/eval_model.h"

namespace ssli::study {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

bool ReadJson(const std::string& path, Json* json, std::string* error) {
  std::string text;
  if (!io::ReadFileToString(path, &text, error)) return false;
  try {
    *json = Json::parse(text);
  } catch (const std::exception& e) {
    *error = path + ": not JSON: " + e.what();
    return false;
  }
  return true;
}

// Trains the run unless RUN/trained.json says it was; continues a stopped
// run from its last.ckpt.
bool Train(const AblationOptions& options, const AblationRun& run, Json* trained,
           std::string* error) {
  const std::string marker = run.run_dir + "/trained.json";
  if (fs::exists(marker)) return ReadJson(marker, trained, error);
  io::DatasetCacheReader train;
  if (!train.Open(options.train_cache, error)) return false;
  solver::NetTrainingOptions training;
  if (!MakeRunTrainingOptions(options, run, &training, train.size(), error)) return false;
  training.resume = fs::exists(run.run_dir + "/last.ckpt");
  // Killed before its first checkpoint, a run has nothing worth keeping.
  training.overwrite = !training.resume;
  training.caller_files = {"worker.log"};
  LOG(INFO) << run.key << (training.resume ? ": resuming training" : ": training");
  solver::NetTrainingResult result;
  if (!solver::TrainNetwork(training, &result, error)) return false;
  if (!result.already_complete && !result.summary.IsSolutionUsable()) {
    *error = run.key + ": training failed: " + result.summary.BriefReport();
    return false;
  }
  // The whole run's figures (over resumes) come from its run summary.
  Json summary;
  if (!ReadJson(run.run_dir + "/run_summary.json", &summary, error)) return false;
  (*trained)["train_scenes"] = result.train.scenes;
  (*trained)["steps"] = options.budget_steps;
  (*trained)["run_summary"] = summary;
  return io::WriteFileAtomically(marker, trained->dump(2) + "\n", error);
}

// Validation minFDE_6 at each validated step of the training log.
bool LearningCurve(const std::string& run_dir, Json* curve, std::string* error) {
  *curve = Json::array();
  std::ifstream in(run_dir + "/train_log.jsonl");
  if (!in) {
    *error = run_dir + "/train_log.jsonl: cannot be read";
    return false;
  }
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    Json record;
    try {
      record = Json::parse(line);
    } catch (const std::exception& e) {
      *error = run_dir + "/train_log.jsonl:" + std::to_string(line_number) + ": " + e.what();
      return false;
    }
    if (record.contains("val") && record["val"]["min_fde_6"].is_number()) {
      curve->push_back(Json::array({record["step"], record["val"]["min_fde_6"]}));
    }
  }
  return true;
}

// Evaluates last.ckpt on `cache` into RUN/<name>/metrics.json and returns
// that JSON without its per-scene values.
bool Evaluate(const AblationRun& run, const std::string& cache, const std::string& name,
              bool per_scene, Json* metrics, std::string* error) {
  const std::string dir = run.run_dir + "/" + name;
  const std::string metrics_path = dir + "/metrics.json";
  if (!fs::exists(metrics_path)) {
    EvalModelOptions eval;
    eval.checkpoint_path = run.run_dir + "/last.ckpt";
    eval.eval.cache_path = cache;
    eval.eval.out_dir = dir;
    eval.eval.threads = 1;
    eval.eval.write_predictions = false;
    eval.eval.per_scene_json = per_scene;
    eval.eval.progress = false;
    eval.eval.table_model = run.variant.label;
    metrics::EvalSummary summary;
    if (!EvaluateModelOnCache(eval, &summary, error)) return false;
  }
  if (!ReadJson(metrics_path, metrics, error)) return false;
  metrics->erase("scenes");
  return true;
}

}  // namespace

bool CheckpointBlocksHash(const std::string& checkpoint_path,
                          const std::vector<std::string>& blocks, std::string* hash,
                          std::string* error) {
  solver::TrainedNet trained;
  if (!solver::LoadTrainedNet(checkpoint_path, &trained, error)) return false;
  uint64_t h = 1469598103934665603ull;
  for (const solver::ParameterBlockRange& b : solver::NetParameterBlocks(*trained.net)) {
    if (std::find(blocks.begin(), blocks.end(), b.name) == blocks.end()) continue;
    const auto* bytes =
        reinterpret_cast<const unsigned char*>(trained.parameters->values() + b.offset);
    for (int64_t i = 0; i < b.size * static_cast<int64_t>(sizeof(float)); ++i) {
      h = (h ^ bytes[i]) * 1099511628211ull;
    }
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, h);
  *hash = text;
  return true;
}

bool RunAblationWorker(const AblationOptions& options, const AblationRun& run, std::string* error) {
  if (fs::exists(run.result_path)) return true;
  std::error_code ec;
  fs::create_directories(run.run_dir, ec);
  fs::create_directories(fs::path(run.result_path).parent_path(), ec);
  if (ec) {
    *error = run.run_dir + ": " + ec.message();
    return false;
  }
  Json trained;
  if (!Train(options, run, &trained, error)) return false;

  Json result;
  result["key"] = run.key;
  result["variant"] = run.variant.name;
  result["label"] = run.variant.label;
  result["a2a"] = run.variant.a2a;
  result["pretext"] = run.variant.pretext;
  result["task_weighting"] = run.variant.task_weighting;
  result["seed"] = run.seed;
  result["plan"] = Json::parse(options.PlanJson());
  const Json& summary = trained["run_summary"];
  Json train;
  train["train_scenes"] = trained["train_scenes"];
  train["steps"] = trained["steps"];
  for (const char* key : {"num_parameters", "scenes_per_second", "time", "termination"}) {
    if (summary.contains(key)) train[key] = summary[key];
  }
  result["train"] = train;
  Json curve;
  if (!LearningCurve(run.run_dir, &curve, error)) return false;
  Json val, nonint;
  if (!Evaluate(run, options.val_cache, "eval_val", /*per_scene=*/true, &val, error)) return false;
  // The final weights' point of the curve, if the log's last validation was earlier.
  const int64_t last_step = curve.empty() ? -1 : curve.back()[0].get<int64_t>();
  if (last_step < options.budget_steps && val["curated"]["minFDE_6"].is_number()) {
    curve.push_back(Json::array({options.budget_steps, val["curated"]["minFDE_6"]}));
  }
  result["curve"] = curve;
  result["val"] = val;
  if (!options.nonint_cache.empty()) {
    if (!Evaluate(run, options.nonint_cache, "eval_nonint", false, &nonint, error)) return false;
    result["nonint"] = nonint;
  }
  std::string hash;
  if (!CheckpointBlocksHash(run.run_dir + "/last.ckpt", {"actor_net", "map_net", "m2a", "header"},
                            &hash, error)) {
    return false;
  }
  result["backbone_fnv1a"] = hash;
  return io::WriteFileAtomically(run.result_path, result.dump(2) + "\n", error);
}

}  // namespace ssli::study
