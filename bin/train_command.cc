// ssli train: trains the SSL-Interactions network on a labeled dataset cache
// (SPEC §5, §6) and keeps the run in --out (solver/net_trainer.h).
//
//   ssli train --train=out/train/dataset.cache --val=out/val/dataset.cache
//              --out=runs/rg --variant=baseline --pretext=rg --epochs=36
//              [--task_weighting=uncertainty]
//              --batch_size=32 --seed=1 --threads=2 [--solver=lbfgs] [--resume]
//   mpirun -np 4 ssli train ... --threads=1     (data-parallel,
//   solver/rank_group.h)
//
// Exit code 0 when the run completed (or was stopped by --max_steps), 1 when
// it could not start or ended with a failure, 2 for bad flags.
#include <iostream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "bin/precision_flag.h"
#include "solver/net_trainer.h"
#include "solver/net_training_report.h"
#include "solver/net_variant.h"
#include "study/target_validation.h"

DEFINE_string(variant, "baseline", "baseline (with A2A) or no_a2a (SPEC §5)");
DEFINE_string(pretext, "none",
              "pretext tasks trained with lambda = 1: none, all, or a comma "
              "list of rg, cd, dm, ti");
DEFINE_string(task_weighting, "fixed",
              "pretext loss weights: fixed (lambda = 1, the paper) or uncertainty "
              "(learned per task, Kendall et al. 2018; shown as weight_* in the logs)");
DEFINE_int32(epochs, 36, "epochs to train (counted over resumes)");
DEFINE_int32(shards, 0,
             "shards per batch on this process (0: about 4 scenes a shard, at least one per "
             "thread: 8 for a batch of 32 on 1, 2, 4 or 8 threads; with --resume, the run's "
             "own count); results depend on the total shard count (x the mpirun ranks) only: "
             "a resumed run is bit-identical with the same count");
DEFINE_int64(check_replicas_every, 0,
             "under mpirun: compare a hash of every rank's parameters and Adam moments "
             "every this many steps, stop if they differ (0: never)");
DEFINE_int64(gradient_bucket_bytes, ssli::solver::NetTrainingOptions().gradient_bucket_bytes,
             "under mpirun: sum the gradient across ranks during the backward pass, in "
             "buckets of about this many bytes (0: after it); the same results either way");
DEFINE_int64(gradient_last_bucket_bytes,
             ssli::solver::NetTrainingOptions().gradient_last_bucket_bytes,
             "under mpirun, with buckets: the bucket summed last (the parameters the "
             "backward pass frees last) holds at most this many bytes (0: no such bucket)");
DEFINE_string(solver, "adam", "adam, or lbfgs (Ceres, one fixed batch; fine-tuning)");
DEFINE_bool(resume, false, "continue the run in --out from its last.ckpt");
DEFINE_int32(val_every, 1, "validate every this many epochs (0: only at the end)");
DEFINE_int32(lr_decay_epoch, -1, "0-based epoch from which --lr_decayed is used; -1: never");
DEFINE_int64(lr_decay_step, -1, "0-based step from which --lr_decayed is used; -1: never");
DEFINE_int64(checkpoint_every, 0, "also write last.ckpt every this many steps (0: epoch ends)");
DEFINE_int64(log_every, 1, "train_log.jsonl every this many steps (epoch ends always)");
DEFINE_int32(max_nonfinite, 5, "stop after this many non-finite steps in a row");

namespace ssli {
namespace {

int RunTrain(const std::vector<std::string>& args) {
  if (!args.empty()) {
    std::cerr << "ssli train: unexpected argument '" << args[0] << "'\n";
    return 2;
  }
  if (FLAGS_train.empty() || FLAGS_out.empty()) {
    std::cerr << "ssli train: --train and --out are required\n";
    return 2;
  }
  std::string error;
  if (!ApplyPrecisionFlag(&error)) {
    std::cerr << "ssli train: " << error << "\n";
    return 2;
  }
  solver::NetTrainingOptions options;
  options.train_cache = FLAGS_train;
  options.val_cache = FLAGS_val;
  options.validation = study::TargetValidationScorer();
  options.run_dir = FLAGS_out;
  if (!solver::MakeNetVariant(FLAGS_variant, FLAGS_pretext, FLAGS_task_weighting, &options.net,
                              &options.weights, &error) ||
      (FLAGS_net_width != 128 && !solver::SetNetWidth(FLAGS_net_width, &options.net, &error)) ||
      !solver::SetA2aInit(FLAGS_a2a_init, &options.net, &error)) {
    std::cerr << "ssli train: " << error << "\n";
    return 2;
  }
  if (!solver::ParseTrainingSolver(FLAGS_solver, &options.solver, &error)) {
    std::cerr << "ssli train: " << error << "\n";
    return 2;
  }
  options.adam.learning_rate = FLAGS_lr;
  options.adam.decayed_learning_rate = FLAGS_lr_decayed;
  options.adam.decay_at_epoch = FLAGS_lr_decay_epoch;
  options.adam.decay_at_iteration = FLAGS_lr_decay_step;
  options.adam.batch_size = FLAGS_batch_size;
  options.adam.seed = static_cast<uint64_t>(FLAGS_seed);
  options.adam.max_epochs = FLAGS_epochs;
  options.adam.max_consecutive_nonfinite = FLAGS_max_nonfinite;
  if (options.solver == solver::TrainingSolver::kLbfgs) {
    options.lbfgs_batch_size = FLAGS_batch_size;
    if (FLAGS_max_steps >= 0) options.lbfgs_max_iterations = static_cast<int>(FLAGS_max_steps);
  } else {
    options.adam.max_iterations = FLAGS_max_steps;
  }
  options.threads = FLAGS_threads;
  options.shards = FLAGS_shards;
  options.check_replicas_every = FLAGS_check_replicas_every;
  options.gradient_bucket_bytes = FLAGS_gradient_bucket_bytes;
  options.gradient_last_bucket_bytes = FLAGS_gradient_last_bucket_bytes;
  options.resume = FLAGS_resume;
  options.overwrite = FLAGS_overwrite;
  options.validate_every_epochs = FLAGS_val_every;
  options.checkpoint_every_iterations = FLAGS_checkpoint_every;
  options.log_every_iterations = FLAGS_log_every;
  if (!options.IsValid(&error)) {
    std::cerr << "ssli train: " << error << "\n";
    return 2;
  }
  solver::NetTrainingResult result;
  if (!solver::TrainNetwork(options, &result, &error)) {
    std::cerr << "ssli train: " << error << "\n";
    return 1;
  }
  std::cout << solver::NetTrainingReport(options, result);
  return result.already_complete || result.summary.IsSolutionUsable() ? 0 : 1;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(train, "train the network on a labeled cache (checkpoints, logs, reports)",
                      "out,seed,train,val,batch_size,net_width,a2a_init,lr,lr_decayed,precision,"
                      "overwrite,threads,max_steps",
                      ssli::RunTrain);
SSLI_COMMAND_USAGE(train,
                   "ssli train --train=CACHE [--val=CACHE] --out=RUN_DIR [--resume | --overwrite]");
SSLI_COMMAND_FLAG(train, threads, "1",
                  "threads of this process (at most 256; more than its CPUs are capped). They run "
                  "the batch's shards, or with one shard its kernels (see --shards)");
SSLI_COMMAND_FLAG(train, max_steps, "",
                  "stop after this many steps in total (adam); LBFGS iterations (lbfgs, default "
                  "50); -1: no limit");
