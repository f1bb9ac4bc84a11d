// The type-of-interaction pretext cost L_TI (SPEC §4/§6, paper eq. 19):
// cross-entropy over the 5 TI classes (close-lead, close-follow,
// left-turn-lead, left-turn-follow, weak) of the target's best mode k*_T,
// averaged over each target's scored pairs, then over targets
// (pretext_pair.h, pretext_cross_entropy.h).
//
//   std::vector<ClassPair> pairs = ...;   // labels in [0, kNumClasses)
//   InteractionTypeCost cost(pairs, /*num_modes=*/6);
//   double value;
//   cost(logits, &value);   // (P, K * kNumClasses): mode k at columns [k C, (k + 1) C)
#pragma once

#include "interact/label_classes.h"
#include "losses/pretext_class_cost.h"

namespace ssli::losses {

struct InteractionTypeTask {
  static constexpr const char* kName = "interaction_type";
  // SPEC §4 TI: close-lead, close-follow, left-turn-lead, left-turn-follow, weak
  static constexpr int kNumClasses = interact::kNumInteractions;
};
using InteractionTypeCost = PretextClassCost<InteractionTypeTask>;

}  // namespace ssli::losses
