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
// uninterrupted run bit for bit (same options and threads); resuming a run
// that already did all its steps changes nothing (result->already_complete).
// Each step's log line is written before its checkpoint, so a kill between
// the two loses nothing: the resumed run drops log lines past its checkpoint
// and writes them again.
//
//   NetTrainingOptions options;
//   options.train_cache = "train/dataset.cache";  options.val_cache = "val/dataset.cache";
//   options.run_dir = "runs/baseline";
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
#include "solver/target_metrics.h"
#include "solver/training_summary.h"

namespace ssli::solver {

struct NetTrainingOptions {
  // False with a message naming the first invalid field.
  bool IsValid(std::string* error) const;

  std::string train_cache;  // a labeled dataset cache (`ssli label`)
  std::string val_cache;    // optional (empty: no validation)
  std::string run_dir;      // created if missing

  // The network (variant: use_a2a; pretext heads) and which pretext losses
  // are trained, with their lambdas. A task enabled in `weights` needs its
  // head in `net`.
  nets::NetConfig net;
  losses::LossWeights weights;

  // "adam" (epochs of shuffled batches) or "lbfgs" (Ceres LBFGS on one fixed
  // batch of lbfgs_batch_size scenes drawn with the seed; for fine-tuning,
  // e.g. resuming an Adam run with solver lbfgs). An LBFGS checkpoint holds
  // no Adam state, so only LBFGS can resume it.
  std::string solver = "adam";
  // Learning rates, batch size, epochs, max_iterations, seed (also the
  // parameter initialisation's), decay point. `callbacks` must be empty:
  // the trainer installs its own.
  AdamOptions adam;
  int lbfgs_max_iterations = 50;
  int lbfgs_batch_size = 32;

  int threads = 1;                // kernel threads (nets/kernels SetNumThreads)
  bool resume = false;            // continue the run in run_dir from last.ckpt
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
inline constexpr const char* kRunFiles[] = {"last.ckpt",        "best.ckpt",
                                            "train_log.jsonl",  "options.json",
                                            "solver_report.txt", "run_summary.json"};

// The options as JSON (options.json and the checkpoints' options_json).
std::string NetTrainingOptionsToJson(const NetTrainingOptions& options, const CacheScan& train);

struct NetTrainingResult {
  TrainingSummary summary;  // Adam's, or LBFGS's per-iteration summary
  bool ran_lbfgs = false;
  LbfgsSummary lbfgs;  // when ran_lbfgs
  CacheScan train, val;
  int64_t num_parameters = 0;
  // The last validation of the run (count 0 if none), and the best score
  // over the run including earlier sessions (+inf if none).
  TargetMetrics last_validation;
  double best_score = 0;
  double validation_seconds = 0;  // spent in validation this session
  double checkpoint_seconds = 0;  // writing checkpoints this session
  double logging_seconds = 0;     // writing train_log.jsonl this session
  double scenes_per_second = 0;   // training samples / solver time, this session
  // Resume of a run that had already done every planned step: nothing was
  // trained or written; summary is empty.
  bool already_complete = false;
  int64_t completed_steps = 0;    // last.ckpt's step count when already_complete
};

// See the header comment. True when the run was set up and ran (then
// result->summary says how it ended: a run that stopped on non-finite
// steps is FAILURE there); false with the reason otherwise.
bool TrainNetwork(const NetTrainingOptions& options, NetTrainingResult* result, std::string* error);

}  // namespace ssli::solver
