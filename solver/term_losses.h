// The loss terms of docs/design.md §6 on one batch's network outputs, for
// training: each term's functor (losses/) as a row-cost node on the outputs'
// tape (losses/row_cost_loss.h), its rows chosen once from the output
// values (the best modes k* are found once and shared by the main terms and
// every pretext task), with the count its value is normalised by (a batch
// split in shards renormalises by the shards' total,
// net_objective_sharded.cc).
//
//   const std::vector<losses::BestMode> best = losses::FindBestModes(truth, 6, out.reg.value());
//   std::array<TermLoss, losses::kNumMainLossTerms> main = MainLoss(out, truth, best, 6);
//   TermLoss rg = PretextLoss(0, out.pretext[0], batch.pairs(), batch.pair_labels(), best, 6);
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "interact/pretext_labels.h"
#include "losses/best_mode.h"
#include "losses/future_truth.h"
#include "losses/loss_weights.h"
#include "nets/ssli_net.h"

namespace ssli::solver {

// One term's 1 x 1 loss (a constant 0 without rows) and its normaliser
// count: valid (actor, step) pairs, active hinge terms, or targets with a
// scored pair (0: the term has no contribution).
struct TermLoss {
  nets::Var<float> loss;
  int64_t count = 0;
};

// The main loss's terms in losses::CostTermNames() order: trajectory
// regression on out.reg, mode confidence on out.cls. best: FindBestModes on
// truth, num_modes and out.reg.
std::array<TermLoss, losses::kNumMainLossTerms> MainLoss(const nets::NetOutputs<float>& out,
                                                         const losses::FutureTruth& truth,
                                                         const std::vector<losses::BestMode>& best,
                                                         int num_modes);

// Pretext task `task`'s loss on its head's output: each interacting pair
// scored on its target's best mode k*, with the task's label and mask,
// averaged over the target's scored pairs and then over targets
// (losses/pretext_pair.h).
TermLoss PretextLoss(int task, const nets::Var<float>& output,
                     const std::vector<nets::ActorPair>& pairs,
                     const std::vector<interact::PretextLabels>& labels,
                     const std::vector<losses::BestMode>& best, int num_modes);

}  // namespace ssli::solver
