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

#include <vector>

#include "interact/label_classes.h"
#include "losses/pretext_cross_entropy.h"

namespace ssli::losses {

class DirectionOfMovementCost final {
 public:
  static constexpr const char* kName = "direction_of_movement";
  static constexpr int kNumClasses = kNumDmClasses;  // SPEC §4 DM: receding, closing, steady

  // Every scored pair's mode is < num_modes and its label < kNumClasses.
  DirectionOfMovementCost(const std::vector<ClassPair>& pairs, int num_modes)
      : impl_(pairs, num_modes) {}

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
