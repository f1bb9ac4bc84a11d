// One pretext task's SPEC §6 loss on a batch, from its head's output: each
// interacting pair scored on its target's best mode k*, with the task's
// label and mask, averaged over the target's scored pairs and then over
// targets (losses/pretext_pair.h).
//
//   bool scored;
//   Var<float> rg = PretextLoss(0, out.pretext[0], batch.pairs(),
//   batch.pair_labels(),
//                               best, /*num_modes=*/6, &scored, nullptr);
#pragma once

#include <cstdint>
#include <vector>

#include "interact/pretext_labels.h"
#include "losses/best_mode.h"
#include "nets/ssli_net.h"

namespace ssli::solver {

// `any_scored`: whether some pair counts (otherwise the loss is the
// constant 0). `scored_targets` (optional): the number of targets with a
// scored pair, the average's outer normaliser.
nets::Var<float> PretextLoss(int task, const nets::Var<float>& output,
                             const std::vector<nets::ActorPair>& pairs,
                             const std::vector<interact::PretextLabels>& labels,
                             const std::vector<losses::BestMode>& best, int num_modes,
                             bool* any_scored, int64_t* scored_targets);

}  // namespace ssli::solver
