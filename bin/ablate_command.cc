// ssli ablate: the paper's ablation study (Tables I and II, SPEC §8) --
// every variant of study/ablation_plan.h for each seed, trained and
// evaluated, then the tables, the learning curves and the qualitative
// figure.
//
//   ssli ablate --train=study/train_int/dataset.cache --val=study/val_int/dataset.cache
//               --nonint=study/val_nonint/dataset.cache --out=results/ablate --seeds=3
//               --max_steps=2000 [--variants=baseline,dm] [--threads=2]
//               [--data=data/study/val --map=data/study/maps]   (the qualitative figure)
//
// The study itself is study/ablation_study.h: each run is one child process
// (`ssli ablate ... --worker=<run>`, one kernel thread, study/ablation_worker.h),
// --threads of them at a time; its output goes to
// DIR/runs/<variant>/seed<k>/worker.log. Resumable: kill the study at any
// moment and run the same command again -- finished runs (their
// DIR/results/<run>.json) are kept, stopped ones continue from their last
// checkpoint. A study directory refuses other options (DIR/plan.json).
// Writes DIR/table1.md/.json, DIR/table2.md/.json, DIR/val_curve.svg,
// DIR/qualitative.svg (with --data), and prints the tables; --tables_only
// does only that, from the runs finished so far.
#include <signal.h>
#include <sys/prctl.h>

#include <iostream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "bin/precision_flag.h"
#include "study/ablation_plan.h"
#include "study/ablation_study.h"
#include "study/ablation_worker.h"

DEFINE_string(nonint, "", "labeled non-interactive validation cache (ni-minFDE_6); empty: none");
DEFINE_int32(seeds, 3, "seeds per variant (1..seeds)");
DEFINE_string(variants, "",
              "comma list of variants (no_a2a, no_a2a_all, baseline, rg, cd, dm, ti, all, "
              "all_learned); empty: all");
DEFINE_int32(val_points, 5, "validations per run for the learning curve");
DEFINE_int32(figure_scenes, 4,
             "scenes of the qualitative figure where the pretext model gains most");
DEFINE_bool(tables_only, false,
            "only write the tables and figures of the runs finished so far (no training; "
            "safe while the study runs)");
DEFINE_string(worker, "", "(internal) run only this run key, e.g. dm.seed2");

namespace ssli {
namespace {

study::AblationOptions OptionsFromFlags() {
  study::AblationOptions o;
  o.train_cache = FLAGS_train;
  o.val_cache = FLAGS_val;
  o.nonint_cache = FLAGS_nonint;
  o.out_dir = FLAGS_out;
  o.variants = SplitCommas(FLAGS_variants);
  o.seeds = FLAGS_seeds;
  o.budget_steps = FLAGS_max_steps;
  o.batch_size = FLAGS_batch_size;
  o.learning_rate = FLAGS_lr;
  o.decayed_learning_rate = FLAGS_lr_decayed;
  o.net_width = FLAGS_net_width;
  o.validation_points = FLAGS_val_points;
  o.precision = FLAGS_precision;
  o.a2a_init = FLAGS_a2a_init;
  return o;
}

// A child of the study (study/ablation_study.h): one run.
int RunWorker(const study::AblationOptions& options) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // a killed study takes its workers along
  for (const study::AblationRun& run : study::PlanRuns(options)) {
    if (run.key != FLAGS_worker) continue;
    std::string error;
    if (!study::RunAblationWorker(options, run, &error)) {
      std::cerr << "ssli ablate: " << run.key << ": " << error << "\n";
      return 1;
    }
    return 0;
  }
  std::cerr << "ssli ablate: --worker=" << FLAGS_worker << ": no such run in the plan\n";
  return 2;
}

int RunAblate(const std::vector<std::string>& args) {
  if (!args.empty()) {
    std::cerr << "ssli ablate: unexpected argument '" << args[0] << "'\n";
    return 2;
  }
  study::AblationStudyOptions study;
  study.plan = OptionsFromFlags();
  study.parallel = FLAGS_threads;
  study.scene_dir = FLAGS_data;
  study.map = FLAGS_map;
  study.figure_scenes = FLAGS_figure_scenes;
  std::string error;
  if (!study.plan.IsValid(&error) || !ApplyPrecisionFlag(&error)) {
    std::cerr << "ssli ablate: " << error << "\n";
    return 2;
  }
  if (study.parallel < 1) {
    std::cerr << "ssli ablate: --threads must be >= 1\n";
    return 2;
  }
  if (!FLAGS_worker.empty()) return RunWorker(study.plan);
  const bool ok = FLAGS_tables_only ? study::WriteAblationTables(study, &error)
                                    : study::RunAblationStudy(study, &error);
  if (!ok) std::cerr << "ssli ablate: " << error << "\n";
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(ablate,
                      "the paper's ablation study: train and evaluate every variant and seed, "
                      "write Tables I and II (resumable)",
                      "out,data,map,train,val,batch_size,net_width,a2a_init,lr,lr_decayed,"
                      "precision,threads,max_steps",
                      ssli::RunAblate);
SSLI_COMMAND_FLAG(ablate, threads, "", "runs trained at the same time (one kernel thread each)");
SSLI_COMMAND_FLAG(ablate, max_steps, "2000",
                  "Adam steps per run (lr decays at 32/36 of it, as LaneGCN's schedule)");
SSLI_COMMAND_FLAG(ablate, data, "",
                  "the validation CSV scenes (<scene>.csv) for the qualitative figure; empty: no "
                  "figure");
SSLI_COMMAND_FLAG(ablate, out, "", "the study directory (plan.json, runs/, tables, figures)");
