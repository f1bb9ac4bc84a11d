// The closest-distance pretext cost L_CD (SPEC §4/§6, paper eq. 11): cross-entropy
// over the 4 CD classes (closest distance binned at 5 / 10 / 15 m) of the
// target's best mode k*_T, averaged over each target's scored pairs, then
// over targets (pretext_pair.h, pretext_cross_entropy.h).
//
//   std::vector<ClassPair> pairs = ...;   // labels in [0, kNumClasses)
//   ClosestDistanceCost cost(pairs, /*num_modes=*/6);
//   double value;
//   cost(logits, &value);   // (P, K * kNumClasses): mode k at columns [k C, (k + 1) C)
#pragma once

#include "interact/label_classes.h"
#include "losses/pretext_class_cost.h"

namespace ssli::losses {

struct ClosestDistanceTask {
  static constexpr const char* kName = "closest_distance";
  static constexpr int kNumClasses =
      interact::kNumCdClasses;  // SPEC §4 CD: <=5, 5-10, 10-15, >15 m
};
using ClosestDistanceCost = PretextClassCost<ClosestDistanceTask>;

}  // namespace ssli::losses
