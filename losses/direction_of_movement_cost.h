// The direction-of-movement pretext cost L_DM (SPEC §4/§6, paper eq. 14):
// cross-entropy over the 3 DM classes (receding, closing, steady) of the
// target's best mode k*_T, averaged over each target's scored pairs, then
// over targets (pretext_pair.h, pretext_cross_entropy.h).
//
//   std::vector<ClassPair> pairs = ...;   // labels in [0, kNumClasses)
//   DirectionOfMovementCost cost(pairs, /*num_modes=*/6);
//   double value;
//   cost(logits, &value);   // (P, K * kNumClasses): mode k at columns [k C, (k + 1) C)
#pragma once

#include "interact/label_classes.h"
#include "losses/pretext_class_cost.h"

namespace ssli::losses {

struct DirectionOfMovementTask {
  static constexpr const char* kName = "direction_of_movement";
  static constexpr int kNumClasses =
      interact::kNumDmClasses;  // SPEC §4 DM: receding, closing, steady
};
using DirectionOfMovementCost = PretextClassCost<DirectionOfMovementTask>;

}  // namespace ssli::losses
