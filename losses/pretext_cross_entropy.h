// The shared body of the classification pretext costs (CD, DM, TI; SPEC §4,
// paper eqs. 11, 14, 19): cross-entropy of the logits of the target's best
// mode k*_T against the pair's class, averaged over each target's scored
// pairs, then over targets (pretext_pair.h). Use ClosestDistanceCost,
// DirectionOfMovementCost or InteractionTypeCost, which fix the class count.
//
// -log softmax(z)[y] = log sum_c exp(z_c - m) + m - z_y, with the shift m the
// largest logit's value part (a constant: the derivative is unchanged).
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include <glog/logging.h>

#include "losses/pretext_pair.h"
#include "losses/scalar_part.h"

namespace ssli::losses::internal {

template <int kNumClasses>
class PretextCrossEntropy {
 public:
  PretextCrossEntropy(const std::vector<ClassPair>& pairs, int num_modes)
      : num_pairs_(static_cast<int>(pairs.size())), num_modes_(num_modes) {
    CHECK_GE(num_modes_, 1);
    const std::vector<double> weights = PretextPairWeights(pairs);
    for (int p = 0; p < num_pairs_; ++p) {
      if (!IsScored(pairs[p])) continue;
      CHECK_LT(pairs[p].mode, num_modes_) << "pair " << p;
      CHECK(pairs[p].label >= 0 && pairs[p].label < kNumClasses)
          << "pair " << p << ": class " << pairs[p].label << " of " << kNumClasses;
      terms_.push_back({(static_cast<int64_t>(p) * num_modes_ + pairs[p].mode) * kNumClasses,
                        pairs[p].label, weights[p]});
    }
  }

  // logits: (num_pairs, num_modes * kNumClasses), pair p's mode k at
  // logits[(p * num_modes + k) * kNumClasses + c].
  template <typename T>
  bool operator()(const T* logits, T* cost) const {
    using std::exp;
    using std::log;
    if (!AllFiniteScalars(logits, static_cast<int64_t>(num_pairs_) * num_modes_ * kNumClasses)) {
      return false;
    }
    T sum(0.0);
    for (const Term& term : terms_) {
      const T* z = logits + term.offset;
      double shift = ScalarPart(z[0]);
      for (int c = 1; c < kNumClasses; ++c) shift = std::max(shift, ScalarPart(z[c]));
      T total(0.0);
      for (int c = 0; c < kNumClasses; ++c) total += exp(z[c] - T(shift));
      sum += T(term.weight) * (log(total) + T(shift) - z[term.label]);
    }
    *cost = sum;
    return IsFiniteScalar(*cost);
  }

  // The cost and d cost / d logits = weight * (softmax - one_hot(label)) on
  // each scored pair's mode (overwritten; zero elsewhere), double or float.
  template <typename T>
  bool Gradient(const T* logits, T* cost, T* d_logits) const {
    static_assert(std::is_floating_point_v<T>);
    if (!(*this)(logits, cost)) return false;
    std::fill(d_logits, d_logits + static_cast<int64_t>(num_pairs_) * num_modes_ * kNumClasses,
              T(0));
    for (const Term& term : terms_) {
      const T* z = logits + term.offset;
      double shift = z[0];
      for (int c = 1; c < kNumClasses; ++c) shift = std::max(shift, static_cast<double>(z[c]));
      double p[kNumClasses], total = 0;
      for (int c = 0; c < kNumClasses; ++c) total += p[c] = std::exp(z[c] - shift);
      for (int c = 0; c < kNumClasses; ++c) {
        const double g = term.weight * (p[c] / total - (c == term.label ? 1.0 : 0.0));
        d_logits[term.offset + c] = static_cast<T>(d_logits[term.offset + c] + g);
      }
    }
    return true;
  }

  int num_scored_pairs() const { return static_cast<int>(terms_.size()); }

 private:
  struct Term {
    int64_t offset;  // of the scored mode's logits
    int label;
    double weight;  // PretextPairWeights
  };
  int num_pairs_;
  int num_modes_;
  std::vector<Term> terms_;
};

}  // namespace ssli::losses::internal
