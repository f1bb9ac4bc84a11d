// The runs of the paper's ablation study (`ssli ablate`, paper Tables I and
// II, SPEC §8): which model variants exist, how each (variant, seed) run is
// trained, and where its files live. Pure bookkeeping: no training here.
//
// Variants (SPEC §5; the paper's rows, then one of ours):
//   no_a2a        A2A removed
//   no_a2a_all    A2A removed + all four pretext losses (the stop-gradient
//                 control: must end bit-identical to no_a2a, SPEC §6)
//   baseline      LaneGCN-style model with A2A, no pretext loss
//   rg cd dm ti   baseline + one pretext task (lambda = 1)
//   all           baseline + all four (lambda = 1 each)
//   all_learned   baseline + all four with learned uncertainty weights
//                 (beyond the paper: its stated limitation)
//
// Layout of an ablation directory DIR:
//   DIR/plan.json                      the study's options (a resumed study must match)
//   DIR/results/<variant>.seed<k>.json one small file per finished run (commit these)
//   DIR/runs/<variant>/seed<k>/        the run's checkpoints, logs, eval outputs
//
//   AblationOptions options;
//   options.train_cache = "out/study/train/dataset.cache";
//   options.val_cache = "out/study/val/dataset.cache";
//   options.out_dir = "out/ablate";
//   for (const AblationRun& run : PlanRuns(options)) ...
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "solver/net_trainer.h"

namespace ssli::study {

struct AblationVariant {
  std::string name;                      // "dm"
  std::string label;                     // "+ direction of movement" (the tables' row)
  std::string a2a;                       // "yes" / "no" (the tables' A2A column)
  std::string variant;                   // MakeNetVariant's variant: "baseline" / "no_a2a"
  std::string pretext;                   // MakeNetVariant's pretext: "none", "dm", "all"
  std::string task_weighting = "fixed";  // "fixed" (lambda = 1) or "uncertainty"
};

// Every variant, in the tables' order (above).
const std::vector<AblationVariant>& AllAblationVariants();
// The variant named `name`; false if there is none.
bool FindAblationVariant(const std::string& name, AblationVariant* variant);

struct AblationOptions {
  std::string train_cache;   // labeled, curated training scenes (`ssli label --select=interactive`)
  std::string val_cache;     // labeled, curated validation scenes
  std::string nonint_cache;  // labeled non-interactive validation scenes ("": no ni-minFDE_6)
  std::string out_dir;
  std::vector<std::string> variants;    // names; empty: all
  int seeds = 3;                        // seeds 1..seeds
  int64_t budget_steps = 2000;          // Adam steps per run
  int batch_size = 32;                  // paper: 32
  double learning_rate = 1e-3;          // paper: 1e-3 ...
  double decayed_learning_rate = 1e-4;  // ... then 1e-4
  // The decay point as a fraction of the budget (LaneGCN: epoch 32 of 36).
  double decay_fraction = 32.0 / 36.0;
  int net_width = 128;             // SPEC §5: 128
  int validation_points = 5;       // learning-curve validations per run (>= 1)
  std::string precision = "f32";   // products: f32 or bf16 (nets/precision.h)
  std::string a2a_init = "zero";   // A2A residual init: zero or lanegcn (nets/net_config.h)
  int64_t checkpoint_every = 100;  // steps between last.ckpt writes (resumability)

  // False with the first invalid field (unknown variant names included).
  bool IsValid(std::string* error) const;
  // The options that define the study's numbers, as JSON (plan.json).
  std::string PlanJson() const;
};

struct AblationRun {
  AblationVariant variant;
  int seed = 1;
  std::string key;          // "dm.seed2"
  std::string run_dir;      // DIR/runs/dm/seed2
  std::string result_path;  // DIR/results/dm.seed2.json
};

// The runs, seed-major (every variant of seed 1 in table order, then seed
// 2, ...), so a study stopped early has whole seeds to tabulate.
std::vector<AblationRun> PlanRuns(const AblationOptions& options);

// The `ssli train` options of one run: the variant's network and loss, the
// budget as max_iterations with enough epochs, lr decay at decay_fraction,
// validation validation_points times (evenly spaced), one kernel thread, no
// progress line. False with a message (an unknown weighting, say).
bool MakeRunTrainingOptions(const AblationOptions& options, const AblationRun& run,
                            solver::NetTrainingOptions* training, int64_t train_scenes,
                            std::string* error);

}  // namespace ssli::study
