// ssli eval: the SPEC §7 metrics of a trained network, or of an existing
// predictions file, on the scenes of a (labeled) dataset cache.
//
//   ssli eval --model=runs/base/best.ckpt --data=out/val_labels/dataset.cache --out=out/eval
//             [--threads=2] [--h5]
//   ssli eval --predictions=other/predictions.csv --data=out/val_labels/dataset.cache
//             --out=out/eval_other
//   ssli eval --model=... --data=... --out=out/eval/part0 --shard=0/4   (one of
//   4 tasks) ssli eval --merge=out/eval/part0,...,out/eval/part3 --data=...
//   --out=out/eval mpirun -np 4 ssli eval --model=... --data=... --out=out/eval
//   (both at once)
//
// Prints the metric tables (the layout of the paper's Tables I and II, then
// the metrics per agent class) and writes OUT/metrics.json; with --model
// also OUT/predictions.csv (every actor, city coordinates); with --h5
// OUT/argoverse_forecasting.h5 (the Argoverse competition file of the
// targets). Labels come from the cache (`ssli label`); a cache without them
// gives no interactive metrics.
#include <iostream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "bin/precision_flag.h"
#include "metrics/eval_html_report.h"
#include "metrics/eval_run.h"
#include "solver/rank_group.h"
#include "study/eval_model.h"

DEFINE_string(model, "", "checkpoint of `ssli train` to evaluate (RUN_DIR/best.ckpt)");
DEFINE_int32(eval_batch_size, 8,
             "scenes per forward pass of the network (--model); 8 needs ~300 "
             "MB per thread for "
             "the paper model, 32 ~800 MB and more CPU time here (fresh pages "
             "are costly)");
DEFINE_bool(h5, false, "also write OUT/argoverse_forecasting.h5 (targets; integer scene names)");
DEFINE_bool(eval_scenes, true, "per-scene values in metrics.json (\"scenes\")");
DEFINE_bool(report, false,
            "also write OUT/report.html: the metric tables, sortable metric and per-scene tables, "
            "the worst scenes per metric (docs/reports.md; needs --eval_scenes)");

namespace ssli {
namespace {

int RunEvalCommand(const std::vector<std::string>&) {
  if (!FLAGS_merge.empty()) {
    if (!FLAGS_model.empty() || !FLAGS_predictions.empty() || !FLAGS_shard.empty()) {
      std::cerr << "ssli eval: --merge takes no --model, --predictions or --shard\n";
      return 2;
    }
  } else if (FLAGS_model.empty() == FLAGS_predictions.empty()) {
    std::cerr << "ssli eval: give exactly one of --model and --predictions (or "
                 "--merge)\n";
    return 2;
  }
  std::string error;
  if (!ApplyPrecisionFlag(&error)) {
    std::cerr << "ssli eval: " << error << "\n";
    return 2;
  }
  if (FLAGS_report && !FLAGS_eval_scenes) {
    std::cerr << "ssli eval: --report needs the per-scene values (--eval_scenes)\n";
    return 2;
  }
  metrics::EvalOptions eval;
  eval.cache_path = FLAGS_data;
  eval.out_dir = FLAGS_out;
  eval.threads = FLAGS_threads;
  eval.write_h5 = FLAGS_h5;
  eval.per_scene_json = FLAGS_eval_scenes;
  metrics::EvalSummary summary;
  bool ok = false;
  solver::RankGroup& ranks = solver::RankGroup::World();
  if (!FLAGS_merge.empty()) {
    if (!eval.IsValid(&error)) {
      std::cerr << "ssli eval: " << error << " (--data=CACHE --out=DIR)\n";
      return 2;
    }
    ok = study::MergeEvalShards(SplitCommas(FLAGS_merge), eval, &summary, &error);
  } else if (!FLAGS_model.empty()) {
    study::EvalModelOptions options;
    options.checkpoint_path = FLAGS_model;
    options.batch_size = FLAGS_eval_batch_size;
    options.eval = eval;
    if (!FLAGS_shard.empty() &&
        !ParseShardFlag(FLAGS_shard, &options.shard, &options.num_shards, &error)) {
      std::cerr << "ssli eval: " << error << "\n";
      return 2;
    }
    if (!options.IsValid(&error)) {
      std::cerr << "ssli eval: " << error << " (--data=CACHE --out=DIR)\n";
      return 2;
    }
    if (ranks.size() > 1 && options.num_shards > 1) {
      std::cerr << "ssli eval: --shard and mpirun are two ways to split one "
                   "run; use one\n";
      return 2;
    }
    ok = study::EvaluateModel(options, ranks, &summary, &error);
  } else {
    metrics::EvalPredictionsOptions options;
    options.predictions_path = FLAGS_predictions;
    options.eval = eval;
    if (!options.IsValid(&error)) {
      std::cerr << "ssli eval: " << error << " (--data=CACHE --out=DIR)\n";
      return 2;
    }
    ok = metrics::EvaluatePredictionsOnCache(options, &summary, &error);
  }
  if (!ok) {
    std::cerr << "ssli eval: " << error << "\n";
    return 1;
  }
  if (FLAGS_report && ranks.is_root()) {
    const std::string html = FLAGS_out + "/report.html";
    metrics::EvalOptions described = eval;
    if (FLAGS_merge.empty())
      described.source =
          FLAGS_model.empty() ? "predictions " + FLAGS_predictions : "model " + FLAGS_model;
    if (!metrics::WriteEvalHtmlReport(summary, described, html, &error)) {
      std::cerr << "ssli eval: " << error << "\n";
      return 1;
    }
    summary.written.push_back(html);
  }
  std::cout << summary.tables << "\n" << summary.per_class_table << "\n" << summary.BriefReport();
  // Under mpirun the merged summary is rank 0's. A test split (observation-only
  // scenes) has nothing to score but is a success.
  if (!ranks.is_root()) return 0;
  return summary.report.scenes > 0 || summary.observation_only_scenes > 0 ? 0 : 1;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(
    eval, "SPEC §7 metrics of a model or a predictions.csv on a dataset cache (--data=CACHE)",
    "data,out,shard,merge,precision,threads,predictions", ssli::RunEvalCommand);
SSLI_COMMAND_USAGE(eval,
                   "ssli eval --model=CKPT | --predictions=FILE.csv --data=CACHE --out=DIR "
                   "[--h5] [--report] [--shard=K/N | --merge=DIR,...]");
SSLI_COMMAND_FLAG(eval, data, "",
                  "the dataset cache to evaluate on (`ssli cache` or `ssli label` output, e.g. "
                  "OUT/dataset.cache); a labeled cache adds i-/ni-minFDE_6");
SSLI_COMMAND_FLAG(eval, threads, "", "threads: network kernels and scene scoring");
SSLI_COMMAND_FLAG(eval, predictions, "",
                  "instead of --model: score this predictions.csv (scene,track,mode,prob,step,x,y; "
                  "city coordinates); scenes without a prediction for their target are skipped, "
                  "other actors without one are left out of CAM and i-minFDE_6");
