// The classification pretext costs L_CD, L_DM and L_TI (SPEC §4/§6) as one
// Ceres-style functor over a task's traits (its kName and kNumClasses):
// cross-entropy over the task's classes of the target's best mode k*_T,
// averaged over each target's scored pairs, then over targets
// (pretext_pair.h, pretext_cross_entropy.h). The tasks' own headers
// (closest_distance_cost.h, ...) name the instances.
//
//   std::vector<ClassPair> pairs = ...;   // labels in [0, kNumClasses)
//   ClosestDistanceCost cost(pairs, /*num_modes=*/6);
//   double value;
//   cost(logits, &value);   // (P, K * kNumClasses): mode k at columns [k C, (k + 1) C)
#pragma once

#include <vector>

#include "losses/pretext_cross_entropy.h"

namespace ssli::losses {

template <typename Task>
class PretextClassCost final {
 public:
  static constexpr const char* kName = Task::kName;
  static constexpr int kNumClasses = Task::kNumClasses;
  using Pair = ClassPair;

  // Every scored pair's mode is < num_modes and its label < kNumClasses.
  PretextClassCost(const std::vector<ClassPair>& pairs, int num_modes) : impl_(pairs, num_modes) {}

  // logits: (num_pairs, num_modes * kNumClasses), pair p's mode k class c at
  // logits[(p * num_modes + k) * kNumClasses + c]. cost: one scalar. False
  // iff an input or the cost is not finite.
  template <typename T>
  bool operator()(const T* logits, T* cost) const {
    return impl_(logits, cost);
  }

  // The cost and its analytic gradient d_logits (same shape, overwritten):
  // weight * (softmax - one-hot) on each scored pair's mode, in double or
  // float; agrees with operator() and its Jet gradient (tests).
  template <typename T>
  bool Gradient(const T* logits, T* cost, T* d_logits) const {
    return impl_.Gradient(logits, cost, d_logits);
  }

  int num_scored_pairs() const { return impl_.num_scored_pairs(); }

 private:
  internal::PretextCrossEntropy<kNumClasses> impl_;
};

}  // namespace ssli::losses
