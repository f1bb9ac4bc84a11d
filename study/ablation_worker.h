// One run of the ablation study (`ssli ablate`, study/ablation_plan.h):
// trains the run's variant with its seed, evaluates the final weights
// (last.ckpt: the tables score no checkpoint chosen on the evaluation set)
// on the curated validation cache and on the non-interactive one, and
// writes the run's small results file. Lives in study/ because it joins
// solver/ (training) and metrics/ (study/eval_model.h).
//
// Resumable at every stage: a results file means the run is done; a run
// directory with last.ckpt but no trained.json continues training from it
// (bit-identical to an uninterrupted run, solver/net_trainer.h); a trained
// run is only evaluated again. Everything is written atomically.
//
// The results file (JSON): key, variant, label, a2a, pretext,
// task_weighting, seed; "train" (steps, seconds, scenes_per_second,
// train_scenes); "curve" ([[step, val minFDE_6], ...]); "val" and "nonint"
// (metrics.json of the two evaluations without per-scene values);
// "backbone_fnv1a" (a hash of the actor_net, map_net, m2a and header
// parameters: SPEC §6's control, no_a2a and no_a2a_all must agree).
//
//   std::string error;
//   if (!RunAblationWorker(options, run, &error)) LOG(ERROR) << error;
#pragma once

#include <string>

#include "study/ablation_plan.h"

namespace ssli::study {

bool RunAblationWorker(const AblationOptions& options, const AblationRun& run, std::string* error);

// FNV-1a (64 bit) over the bytes of the named blocks' parameters of a
// checkpoint, as 16 hex digits; false with a message if it cannot be read.
bool CheckpointBlocksHash(const std::string& checkpoint_path,
                          const std::vector<std::string>& blocks, std::string* hash,
                          std::string* error);

}  // namespace ssli::study
