// `ssli eval --model`: runs a trained network (solver/predict.h) over the
// scenes of a dataset cache and scores its forecasts with
// metrics/eval_run.h (metrics.json, predictions.csv of every actor, the
// optional Argoverse HDF5 file). Lives in study/ because it joins solver/
// (the network) and metrics/, which must not depend on each other.
//
//   ssli::study::EvalModelOptions options;
//   options.checkpoint_path = "runs/base/best.ckpt";
//   options.eval.cache_path = "out/val_labels/dataset.cache";
//   options.eval.out_dir = "out/eval";
//   ssli::metrics::EvalSummary summary;
//   std::string error;
//   if (!ssli::study::EvaluateModelOnCache(options, &summary, &error)) LOG(ERROR) << error;
//   std::cout << summary.tables << summary.BriefReport();
//
// The network's forecasts (city coordinates, softmax probabilities, modes
// in branch order) go into predictions.csv unchanged; every actor row of
// every scene is predicted. Data-parallel: eval.threads workers, each with
// single-threaded kernels, take batches of batch_size records in turn,
// predict and score them, and commit them in record order. The batches do
// not depend on the thread count, and neither do the results.
// (One fork per chunk instead of one per op: under a busy machine, OpenMP
// kernels on 2 threads were measured 10-15x slower than on one.)
#pragma once

#include <string>
#include <vector>

#include "metrics/eval_run.h"
#include "solver/rank_group.h"

namespace ssli::study {

struct EvalModelOptions {
  std::string checkpoint_path;  // an `ssli train` checkpoint (best.ckpt / last.ckpt)
  metrics::EvalOptions eval;
  int batch_size = 8;  // scenes per forward pass (memory grows with it)
  // Evaluate only part `shard` of `num_shards` (`--shard=K/N`, one task of
  // a cluster job array, or one MPI rank): a contiguous run of whole
  // chunks of batch_size records, so each forecast is the one the
  // unsharded run makes. MergeEvalShards() joins the parts.
  int shard = 0;
  int num_shards = 1;

  bool IsValid(std::string* error) const;
};

// False with a message for invalid options, an unreadable checkpoint or
// cache, a non-finite network output, or an output that cannot be written.
bool EvaluateModelOnCache(const EvalModelOptions& options, metrics::EvalSummary* summary,
                          std::string* error);

// EvaluateModelOnCache on every rank of `ranks` (`mpirun -np N ssli eval
// --model`): rank r evaluates shard r/N into OUT/.rank<r>, then rank 0
// merges the parts into OUT (MergeEvalShards: the single process's files)
// and removes them; `summary` is the merged one on rank 0. With one rank,
// EvaluateModelOnCache itself. Under several ranks options.num_shards
// must be 1. False on every rank with the first failure's message.
bool EvaluateModel(const EvalModelOptions& options, solver::RankGroup& ranks,
                   metrics::EvalSummary* summary, std::string* error);

// Joins the shards' outputs: their predictions.csv files (in shard order,
// contiguous record runs) into eval.out_dir/predictions.csv, byte for byte
// the unsharded run's, then scores that file against the cache (as `ssli
// eval --predictions`), which reproduces the unsharded metrics.json (its
// "eval" run information apart).
bool MergeEvalShards(const std::vector<std::string>& shard_dirs, const metrics::EvalOptions& eval,
                     metrics::EvalSummary* summary, std::string* error);

}  // namespace ssli::study
