#include "study/eval_model.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <latch>
#include <map>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/atomic_file.h"
#include "nets/isa.h"
#include "nets/kernels/kernels.h"
#include "nets/net_config.h"
#include "nets/product_operand.h"
#include "solver/predict.h"

namespace ssli::study {

namespace {

static_assert(std::is_same_v<solver::CityTrajectory, metrics::FutureXY>,
              "the network's trajectories move into TrackPrediction unchanged");

// The tracks of one forecast, in actor-row order.
metrics::RecordPredictions ToRecordPredictions(solver::ScenePrediction&& scene) {
  metrics::RecordPredictions out;
  out.record = scene.record;
  out.tracks.reserve(scene.actors.size());
  for (solver::PredictedActor& actor : scene.actors) {
    metrics::TrackPrediction t;
    t.scene = scene.name;
    t.track = std::move(actor.track_id);
    t.steps = scene.future_steps;
    t.modes = std::move(actor.modes);
    t.probabilities = std::move(actor.probabilities);
    out.tracks.push_back(std::move(t));
  }
  return out;
}

// The table columns of the network: A2A yes / no, its pretext heads.
void DescribeNet(const nets::NetConfig& config, metrics::EvalOptions* eval) {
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
  if (num_shards < 1 || shard < 0 || shard >= num_shards) {
    if (error) {
      *error = "EvalModelOptions: shard " + std::to_string(shard) + " of " +
               std::to_string(num_shards) + " (must be 0 <= K < N)";
    }
    return false;
  }
  return eval.IsValid(error);
}

bool EvaluateModelOnCache(const EvalModelOptions& options, metrics::EvalSummary* summary,
                          std::string* error) {
  if (!options.IsValid(error)) return false;
  solver::TrainedNet trained;
  if (!solver::LoadTrainedNet(options.checkpoint_path, &trained, error)) return false;

  metrics::EvalOptions eval = options.eval;
  if (eval.source.empty()) eval.source = "model " + options.checkpoint_path;
  eval.isa = nets::DescribeIsa();
  eval.table_model = std::filesystem::path(options.checkpoint_path).stem().string();
  DescribeNet(trained.net->config(), &eval);
  metrics::CacheEvaluation evaluation;
  if (!evaluation.Open(eval, error)) return false;

  // A chunk is one forward pass of batch_size records, the same whatever
  // the thread count (so are the results, bit for bit).
  const int64_t chunk = options.batch_size;
  const int64_t num_records = evaluation.cache().size();
  const int64_t all_chunks = (num_records + chunk - 1) / chunk;
  // This shard's chunks: [first_chunk, num_chunks).
  const int64_t first_chunk = all_chunks * options.shard / options.num_shards;
  const int64_t num_chunks = all_chunks * (options.shard + 1) / options.num_shards;
  const int workers = static_cast<int>(
      std::min<int64_t>(eval.threads, std::max<int64_t>(num_chunks - first_chunk, 1)));
  std::atomic<int64_t> next_chunk{first_chunk};
  std::mutex mutex;
  // Chunks are committed in chunk order (the output files and the per-scene
  // lists do not depend on the thread count). A worker that finishes ahead
  // parks its scored chunk here and goes on predicting instead of waiting
  // for the chunk before it; whoever completes the next chunk in order
  // commits every parked chunk that follows. At most kMaxParkedChunks wait
  // (a worker that would run further ahead waits), so memory stays bounded
  // even when one chunk takes far longer than the others.
  constexpr int64_t kMaxParkedChunks = 64;
  std::condition_variable committed;
  struct ParkedChunk {
    std::vector<metrics::ScoredScene> scored;
    double predict_seconds = 0;
  };
  std::map<int64_t, ParkedChunk> parked;  // guarded by mutex
  int64_t next_commit = first_chunk;      // guarded by mutex
  bool failed = false;                    // guarded by mutex
  std::string first_error;                // guarded by mutex
  std::latch ready(workers);

  auto work = [&] {
    {
      // Single-threaded kernels on every worker; Eigen's thread count is
      // process-global, so the workers set it one at a time and start
      // predicting only once all have.
      std::lock_guard<std::mutex> lock(mutex);
      nets::kernels::SetNumThreads(1);
    }
    ready.arrive_and_wait();
    std::vector<metrics::RecordPredictions> predicted;
    solver::PredictOptions predict;
    predict.batch_size = options.batch_size;
    // The worker's tape and batch buffers, reused chunk after chunk.
    solver::PredictWorkspace workspace;
    for (int64_t c; (c = next_chunk.fetch_add(1)) < num_chunks;) {
      predict.records.clear();
      for (int64_t r = c * chunk; r < std::min(num_records, (c + 1) * chunk); ++r)
        predict.records.push_back(r);
      predicted.clear();
      std::string problem;
      const auto start = std::chrono::steady_clock::now();
      const bool ok = solver::PredictScenes(
          *trained.net, *trained.parameters, evaluation.cache(), predict,
          [&](solver::ScenePrediction&& scene, std::string*) {
            predicted.push_back(ToRecordPredictions(std::move(scene)));
            return true;
          },
          &workspace, &problem);
      const double predict_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::vector<metrics::ScoredScene> scored;
      if (ok) evaluation.ScoreScenes(predicted, /*threads=*/1, &scored);

      std::unique_lock<std::mutex> lock(mutex);
      committed.wait(lock, [&] { return failed || c - next_commit < kMaxParkedChunks; });
      if (failed) return;
      if (!ok) {
        failed = true;
        first_error = problem;
        committed.notify_all();
        return;
      }
      parked[c] = ParkedChunk{std::move(scored), predict_seconds};
      for (auto next = parked.find(next_commit); next != parked.end();
           next = parked.find(next_commit)) {
        evaluation.AddPredictSeconds(next->second.predict_seconds);
        if (!evaluation.CommitScenes(&next->second.scored, &problem)) {
          failed = true;
          first_error = problem;
          committed.notify_all();
          return;
        }
        parked.erase(next);
        ++next_commit;
        committed.notify_all();
      }
    }
  };
  // Under bf16 the trained weights are rounded once for the whole
  // evaluation, not in every forward pass (docs/kernels.md).
  const nets::FixedBfloat16Weights rounded_weights(trained.parameters->values(),
                                                   trained.parameters->size());
  // The GEMM counter is process-wide: the difference is this evaluation's.
  const int64_t flops_before = nets::kernels::GemmFlops();
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  evaluation.SetNetworkGemmGflop(static_cast<double>(nets::kernels::GemmFlops() - flops_before) /
                                 1e9);
  if (failed) {
    if (error) *error = first_error;
    return false;
  }
  return evaluation.Finish(summary, error);
}

bool MergeEvalShards(const std::vector<std::string>& shard_dirs, const metrics::EvalOptions& eval,
                     metrics::EvalSummary* summary, std::string* error) {
  if (shard_dirs.empty()) {
    *error = "no shard directories to merge";
    return false;
  }
  std::error_code ec;
  std::filesystem::create_directories(eval.out_dir, ec);
  if (ec) {
    *error = eval.out_dir + ": " + ec.message();
    return false;
  }
  // predictions.csv: the first part whole, the header of the others dropped.
  std::string merged;
  for (size_t i = 0; i < shard_dirs.size(); ++i) {
    const std::string path = shard_dirs[i] + "/predictions.csv";
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t header_end = text.find('\n');
    if (!in.good() && !in.eof()) {
      *error = path + ": cannot read";
      return false;
    }
    if (header_end == std::string::npos) {
      *error = path + ": missing or empty (not an `ssli eval --shard` output)";
      return false;
    }
    if (i > 0 && text.compare(0, header_end + 1, merged, 0, merged.find('\n') + 1) != 0) {
      *error = path + ": header differs from " + shard_dirs[0] + "/predictions.csv";
      return false;
    }
    merged.append(text, i == 0 ? 0 : header_end + 1, std::string::npos);
  }
  const std::string merged_path = eval.out_dir + "/predictions.csv";
  if (!io::WriteFileAtomically(merged_path, merged, error)) return false;
  metrics::EvalPredictionsOptions rescore;
  rescore.eval = eval;
  rescore.predictions_path = merged_path;
  return metrics::EvaluatePredictionsOnCache(rescore, summary, error);
}

bool EvaluateModel(const EvalModelOptions& model_options, solver::RankGroup& ranks,
                   metrics::EvalSummary* summary, std::string* error) {
  if (ranks.size() == 1) return EvaluateModelOnCache(model_options, summary, error);
  if (model_options.num_shards != 1) {
    *error = "EvalModelOptions: shards and several ranks are two ways to split one run";
    return false;
  }
  EvalModelOptions options = model_options;
  const std::string out = options.eval.out_dir;
  auto part = [&out](int r) { return out + "/.rank" + std::to_string(r); };
  options.shard = ranks.rank();
  options.num_shards = ranks.size();
  options.eval.out_dir = part(ranks.rank());
  options.eval.progress = options.eval.progress && ranks.is_root();
  metrics::EvalSummary mine;
  if (!ranks.ExchangeStatus(EvaluateModelOnCache(options, &mine, error), error)) return false;
  bool merged = true;
  if (ranks.is_root()) {
    std::vector<std::string> parts;
    for (int r = 0; r < ranks.size(); ++r) parts.push_back(part(r));
    metrics::EvalOptions eval = options.eval;
    eval.out_dir = out;
    eval.source =
        "model " + options.checkpoint_path + " (" + std::to_string(ranks.size()) + " ranks)";
    merged = MergeEvalShards(parts, eval, summary, error);
    for (const std::string& p : parts) {
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
    }
  }
  return ranks.ExchangeStatus(merged, error);
}

}  // namespace ssli::study
