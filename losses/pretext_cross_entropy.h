// The shared body of the classification pretext costs (CD, DM, TI;
// docs/design.md §4, paper eqs. 11, 14, 19): cross-entropy of the logits of
// the target's best mode k*_T against the pair's class, averaged over each
// target's scored pairs, then over targets (pretext_pair.h). Use
// ClosestDistanceCost, DirectionOfMovementCost or InteractionTypeCost,
// which fix the class count.
//
// A row-cost term (row_cost.h): one row per scored pair, reading the
// kNumClasses logits of the pair's mode k*_T; the rows are chosen when the
// cost is built from the pairs (which carry k*_T).
//
// -log softmax(z)[y] = log sum_c exp(z_c - m) + m - z_y, with the shift m the
// largest logit's value part (a constant: the derivative is unchanged).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <glog/logging.h>

#include "losses/pretext_pair.h"
#include "losses/row_cost.h"
#include "losses/scalar_part.h"

namespace ssli::losses::internal {

template <int kNumClasses>
class PretextCrossEntropy {
 public:
  static constexpr int kRowSize = kNumClasses;

  // A scored pair p: logits[input[c]] is class c of its mode k*_T.
  struct Row {
    int64_t input[kRowSize];
    int label;
    double weight;  // PretextPairWeights
  };
  using Selection = RowSelection<Row>;

  PretextCrossEntropy(const std::vector<ClassPair>& pairs, int num_modes)
      : num_pairs_(static_cast<int>(pairs.size())), num_modes_(num_modes) {
    CHECK_GE(num_modes_, 1);
    const std::vector<double> weights = PretextPairWeights(pairs);
    for (int p = 0; p < num_pairs_; ++p) {
      if (!IsScored(pairs[p])) continue;
      CHECK_LT(pairs[p].mode, num_modes_) << "pair " << p;
      CHECK(pairs[p].label >= 0 && pairs[p].label < kNumClasses)
          << "pair " << p << ": class " << pairs[p].label << " of " << kNumClasses;
      Row row{{}, pairs[p].label, weights[p]};
      const int64_t first = (static_cast<int64_t>(p) * num_modes_ + pairs[p].mode) * kNumClasses;
      for (int c = 0; c < kNumClasses; ++c) row.input[c] = first + c;
      selection_.rows.push_back(row);
    }
    selection_.count = ScoredTargets(pairs);
  }

  // The row's cost: weight * -log softmax(z)[label].
  template <typename S>
  bool operator()(const Row& row, const S* z, S* cost) const {
    using std::exp;
    using std::log;
    double shift = ScalarPart(z[0]);
    for (int c = 1; c < kNumClasses; ++c) shift = std::max(shift, ScalarPart(z[c]));
    S total(0.0);
    for (int c = 0; c < kNumClasses; ++c) total += exp(z[c] - S(shift));
    *cost = S(row.weight) * (log(total) + S(shift) - z[row.label]);
    return IsFiniteScalar(*cost);
  }

  // The whole batch: logits: (num_pairs, num_modes * kNumClasses), pair p's
  // mode k at logits[(p * num_modes + k) * kNumClasses + c].
  template <typename S>
  bool operator()(const S* logits, S* cost) const {
    if (!AllFiniteScalars(logits, static_cast<int64_t>(num_pairs_) * num_modes_ * kNumClasses)) {
      return false;
    }
    return SumRows(*this, selection_, logits, cost);
  }

  const Selection& selection() const { return selection_; }
  int num_scored_pairs() const { return static_cast<int>(selection_.rows.size()); }

 private:
  int num_pairs_;
  int num_modes_;
  Selection selection_;
};

}  // namespace ssli::losses::internal
