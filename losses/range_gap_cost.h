// The range-gap pretext cost L_RG (docs/design.md §4/§6, paper eq. 8):
// Smooth-L1 (beta 1) between the predicted range gap of the target's best
// mode k*_T and ||p_T - p_j|| at future step 20, averaged over each
// target's scored pairs, then over targets (pretext_pair.h).
//
// A row-cost term (row_cost.h): one row per scored pair, reading the pair's
// output of mode k*_T; the rows are chosen when the cost is built from the
// pairs (which carry k*_T).
//
//   RangeGapCost cost(pairs, /*num_modes=*/6);
//   double value;
//   cost(out.pretext[0].value(), &value);   // (P, K): mode k at column k
//   Var<float> loss = RowCostLoss(cost, cost.selection(), out.pretext[0]);   // training
#pragma once

#include <vector>

#include <glog/logging.h>

#include "losses/pretext_pair.h"
#include "losses/row_cost.h"
#include "losses/scalar_part.h"
#include "losses/smooth_l1.h"

namespace ssli::losses {

class RangeGapCost final {
 public:
  static constexpr const char* kName = "range_gap";
  static constexpr int kRowSize = 1;
  using Pair = RangeGapPair;

  // A scored pair p: rg[input[0]] is its range gap of mode k*_T.
  struct Row {
    int64_t input[kRowSize];
    double label;   // metres
    double weight;  // PretextPairWeights
  };
  using Selection = RowSelection<Row>;

  // Every scored pair's mode is < num_modes.
  RangeGapCost(const std::vector<RangeGapPair>& pairs, int num_modes, double beta = kSmoothL1Beta)
      : num_pairs_(static_cast<int>(pairs.size())), num_modes_(num_modes), beta_(beta) {
    CHECK_GE(num_modes_, 1);
    CHECK_GT(beta_, 0.0);
    const std::vector<double> weights = PretextPairWeights(pairs);
    for (int p = 0; p < num_pairs_; ++p) {
      if (!IsScored(pairs[p])) continue;
      CHECK_LT(pairs[p].mode, num_modes_) << "pair " << p;
      selection_.rows.push_back(
          {{static_cast<int64_t>(p) * num_modes_ + pairs[p].mode}, pairs[p].label, weights[p]});
    }
    selection_.count = ScoredTargets(pairs);
  }

  // The row's cost: weight * SmoothL1(rg - label).
  template <typename S>
  bool operator()(const Row& row, const S* rg, S* cost) const {
    *cost = S(row.weight) * SmoothL1(rg[0] - S(row.label), beta_);
    return IsFiniteScalar(*cost);
  }

  // The whole batch: rg: (num_pairs, num_modes) predicted range gaps, pair
  // p's mode k at rg[p * num_modes + k]. cost: one scalar. False iff an
  // input or the cost is not finite.
  template <typename S>
  bool operator()(const S* rg, S* cost) const {
    if (!AllFiniteScalars(rg, static_cast<int64_t>(num_pairs_) * num_modes_)) return false;
    return SumRows(*this, selection_, rg, cost);
  }

  // The scored pairs; count = the targets with a scored pair.
  const Selection& selection() const { return selection_; }
  int num_scored_pairs() const { return static_cast<int>(selection_.rows.size()); }

 private:
  int num_pairs_;
  int num_modes_;
  double beta_;
  Selection selection_;
};

}  // namespace ssli::losses
