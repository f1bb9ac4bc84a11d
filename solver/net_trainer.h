// `ssli train` as one library call: trains the SSL-Interactions network
// (SPEC §5) with the SPEC §6 loss on a labeled dataset cache, validating
// on another, and keeps everything a run leaves in RUN_DIR:
//   options.json       these options (plus the training set's size)
//   last.ckpt          parameters + solver state, at every epoch end, every
//                      checkpoint_every_iterations, and when the run stops
//   best.ckpt          the checkpoint with the best validation minFDE_6 (the
//                      lowest mean training loss without a validation set)
//   train_log.jsonl    one record per logged step (solver/train_log.h), epoch
//                      ends carrying "val": {min_fde_6, miss_rate_6, ...}
//   solver_report.txt  the solver's FullReport (solver/solver_report.h)
//   run_summary.json   termination, throughput, time split, validation
// `ssli report RUN_DIR` (run_report.h) reads them back.
//
// Bad input -- a missing or corrupted cache (every record is read and
// checked first, cache_scan.h), an unlabeled cache for pretext training, an
// empty training set, a non-empty RUN_DIR without resume or overwrite, a
// RUN_DIR another process is writing (OutputLock), a missing, corrupted or
// other-architecture checkpoint, or resume options or a training cache that
// change the run -- returns false with the reason before anything in
// RUN_DIR is written. Resuming continues from last.ckpt and reproduces the
// uninterrupted run bit for bit (same options and shard count); resuming a
// run that already did all its steps changes nothing
// (result->already_complete). Each step's log line is written before its
// checkpoint, so a kill between the two loses nothing: the resumed run drops
// log lines past its checkpoint and writes them again.
//
// Under `mpirun -np N` (solver/rank_group.h) every rank runs this call: each
// reads only its own records (its part of each batch, of the scan and of
// validation), the gradients are summed across ranks every step, all ranks
// apply the same Adam step, and rank 0 alone writes RUN_DIR. A rank that
// cannot read its data, or a failed write on rank 0, stops every rank at
// the same step with that message; the last checkpoint stays as it was.
// Resuming with another N continues the same step count, optimizer state
// and epoch permutation (only the rounding of the sums changes).
//
//   NetTrainingOptions options;
//   options.train_cache = "train/dataset.cache";  options.val_cache = "val/dataset.cache";
//   options.run_dir = "runs/baseline";
//   TargetValidation validation;  options.validation = &validation;  // study/
//   options.adam.max_epochs = 36;
//   NetTrainingResult result;
//   if (!TrainNetwork(options, &result, &error)) LOG(FATAL) << error;
//   std::cout << result.summary.BriefReport();
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "losses/loss_weights.h"
#include "nets/net_config.h"
#include "solver/adam_options.h"
#include "solver/cache_scan.h"
#include "solver/lbfgs_solver.h"
#include "solver/net_objective.h"
#include "solver/rank_group.h"
#include "solver/training_solver.h"
#include "solver/training_summary.h"
#include "solver/validation_scorer.h"

namespace ssli::solver {

struct NetTrainingOptions {
  // False with a message naming the first invalid field.
  bool IsValid(std::string* error) const;

  std::string train_cache;  // a labeled dataset cache (`ssli label`)
  std::string val_cache;    // optional (empty: no validation)
  // How validation forecasts are scored (not owned; required with a
  // val_cache): study/target_validation.h, on metrics/ (SPEC §7).
  const ValidationScorer* validation = nullptr;
  std::string run_dir;  // created if missing

  // The network (variant: use_a2a; pretext heads) and which pretext losses
  // are trained, with their lambdas. A task enabled in `weights` needs its
  // head in `net`. Its observed and future steps are replaced by the
  // training cache's horizon (io/horizon.h); a validation cache of another
  // horizon is an error.
  nets::NetConfig net;
  losses::LossWeights weights;

  // Adam (epochs of shuffled batches) or LBFGS (Ceres LBFGS on one fixed
  // batch of lbfgs_batch_size scenes drawn with the seed; for fine-tuning,
  // e.g. resuming an Adam run with solver lbfgs). An LBFGS checkpoint holds
  // no Adam state, so only LBFGS can resume it.
  TrainingSolver solver = TrainingSolver::kAdam;
  // Learning rates, batch size, epochs, max_iterations, seed (also the
  // parameter initialisation's), decay point. `callbacks` must be empty:
  // the trainer installs its own.
  AdamOptions adam;
  int lbfgs_max_iterations = 50;
  int lbfgs_batch_size = 32;

  // Threads of this process (capped at its CPUs, cpu_budget.h). With one
  // shard they run the kernels (intra-op); with more, the shards.
  int threads = 1;
  // The batch is split into ranks x shards parts (solver/batch_split.h),
  // each run on its own tape (net_objective.h); 0: about 4 scenes a shard,
  // at least one per thread (LocalShards).
  // Results depend on the total part count only: the same command with the
  // same count gives the same bytes, and N ranks x 1 shard equal one
  // process with N shards.
  int shards = 0;
  // Every this many steps, compare a hash of the parameters and Adam
  // moments across ranks and stop the run if they differ (0: never).
  int64_t check_replicas_every = 0;
  // Under mpirun: the gradient sum runs during the backward sweep in
  // buckets of about this many bytes (NetObjectiveOptions); 0: after it.
  // The same bits either way.
  int64_t gradient_bucket_bytes = NetObjectiveOptions().gradient_bucket_bytes;
  // With buckets: the bucket summed last holds at most this many bytes
  // (NetObjectiveOptions); 0: none. The same bits either way.
  int64_t gradient_last_bucket_bytes = NetObjectiveOptions().gradient_last_bucket_bytes;
  bool resume = false;  // continue the run in run_dir from last.ckpt
  // Start afresh in a run_dir that holds files: the files a run writes
  // (kRunFiles) are removed first, so nothing of the old run stays.
  bool overwrite = false;
  // Files in run_dir that belong to the caller, not to a run (`ssli ablate`
  // keeps its worker.log there): allowed in a fresh run_dir.
  std::vector<std::string> caller_files;
  int validate_every_epochs = 1;  // validation every this many epochs (and at the end)
  // Also validate after every this many steps (0: epoch ends only), for
  // learning curves of runs shorter than a few epochs (`ssli ablate`).
  int64_t validate_every_iterations = 0;
  int validation_batch_size = 32;
  int64_t checkpoint_every_iterations = 0;  // extra last.ckpt writes; 0: epoch ends only
  int64_t log_every_iterations = 1;  // train_log.jsonl (rejected steps and epoch ends always)
  bool show_progress = true;         // the progress line on stderr, epoch lines on stdout
};

// The files a run writes into run_dir (removed by `overwrite`).
inline constexpr const char* kRunFiles[] = {"last.ckpt",         "best.ckpt",
                                            "train_log.jsonl",   "options.json",
                                            "solver_report.txt", "run_summary.json"};

// The options as JSON (options.json and the checkpoints' options_json).
std::string NetTrainingOptionsToJson(const NetTrainingOptions& options, const CacheScan& train);

struct NetTrainingResult {
  TrainingSummary summary;  // Adam's, or LBFGS's per-iteration summary
  bool ran_lbfgs = false;
  LbfgsSummary lbfgs;  // when ran_lbfgs
  // A resumed LBFGS run: the parameters and the step count continue, but
  // Ceres' LBFGS memory (its curvature pairs) is not checkpointed, so the
  // solve restarts it (stated in run_summary.json and by `ssli train`).
  bool lbfgs_memory_restarted = false;
  CacheScan train, val;
  int64_t num_parameters = 0;
  // The last validation of the run (count 0 if none), and the best score
  // over the run including the calls it resumed from (+inf if none).
  ValidationMetrics last_validation;
  double best_score = 0;
  // The rest covers this call only (`ssli report` says "last session": a
  // resumed run has one session per `ssli train` invocation).
  double validation_seconds = 0;  // spent in validation
  double checkpoint_seconds = 0;  // writing checkpoints
  double logging_seconds = 0;     // writing train_log.jsonl
  double scenes_per_second = 0;   // training samples / solver time
  // "2 ranks x 1 thread": how the run was parallelised, and its shards per
  // step.
  std::string parallel;
  int total_shards = 1;
  // Rank 0's time inside MPI collectives this call (gradient sums, the
  // exchanges of counts and decisions; waiting for slower ranks included),
  // and the bytes it sent.
  double communication_seconds = 0;
  // The part of it that summed gradients and was not hidden behind the
  // backward pass (RankGroup::gradient_sum_seconds).
  double gradient_sum_seconds = 0;
  // The fraction of the overlapped sums' floats already summed when the
  // backward pass ended (RankGroup::hidden_sum_fraction).
  double hidden_sum_fraction = 0;
  int64_t bytes_sent = 0;
  // Resume of a run that had already done every planned step: nothing was
  // trained or written; summary is empty.
  bool already_complete = false;
  int64_t completed_steps = 0;  // last.ckpt's step count when already_complete
};

// options.shards for the run TrainNetwork starts: as given, except that a
// run resumed with 0 (the default) keeps its last.ckpt's count over `ranks`
// ranks (runs from before the count was recorded ran one shard per thread),
// so that it stays bit-identical to the uninterrupted run whatever the
// default was when it started; 0 (LocalShards' default) when the checkpoint
// holds no count the ranks divide or cannot be read.
int StoredShards(const NetTrainingOptions& options, int ranks);

// The shards per batch on this process: options.shards, or with 0 the
// default of nets::DefaultShardCount for the solver's batch over `ranks` x
// options.threads workers (the threads as given, not as capped, so that the
// count, and with it every bit, does not depend on the machine), divided
// among the ranks.
int LocalShards(const NetTrainingOptions& options, int ranks);

// The objective options `ssli train` runs with for `options` on `ranks`,
// with the kernels' thread count set to match (the threads capped at the
// CPUs, cpu_budget.h): one shard on this rank, the kernels use the
// threads; several, the shards do and the kernels run single-threaded.
// Benchmarks call it to time exactly the path of the command.
NetObjectiveOptions PrepareTrainingObjective(const NetTrainingOptions& options, RankGroup* ranks);

// See the header comment. True when the run was set up and ran (then
// result->summary says how it ended: a run that stopped on non-finite
// steps is FAILURE there); false with the reason otherwise.
bool TrainNetwork(const NetTrainingOptions& options, NetTrainingResult* result, std::string* error);

}  // namespace ssli::solver
