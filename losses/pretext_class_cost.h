// The classification pretext costs L_CD, L_DM and L_TI (docs/design.md
// §4/§6) as one Ceres-style row-cost functor over a task's traits (its
// kName and kNumClasses): cross-entropy over the task's classes of the
// target's best mode k*_T, averaged over each target's scored pairs, then
// over targets (pretext_pair.h, pretext_cross_entropy.h, row_cost.h). The
// tasks' own headers (closest_distance_cost.h, ...) name the instances.
//
//   std::vector<ClassPair> pairs = ...;   // labels in [0, kNumClasses)
//   ClosestDistanceCost cost(pairs, /*num_modes=*/6);
//   double value;
//   cost(logits, &value);   // (P, K * kNumClasses): mode k at columns [k C, (k + 1) C)
//   Var<float> loss = RowCostLoss(cost, cost.selection(), logits_var);   // training
#pragma once

#include <vector>

#include "losses/pretext_cross_entropy.h"

namespace ssli::losses {

template <typename Task>
class PretextClassCost final : public internal::PretextCrossEntropy<Task::kNumClasses> {
 public:
  static constexpr const char* kName = Task::kName;
  static constexpr int kNumClasses = Task::kNumClasses;
  using Pair = ClassPair;

  // Every scored pair's mode is < num_modes and its label < kNumClasses.
  PretextClassCost(const std::vector<ClassPair>& pairs, int num_modes)
      : internal::PretextCrossEntropy<kNumClasses>(pairs, num_modes) {}
};

}  // namespace ssli::losses
