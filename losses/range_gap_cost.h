// The range-gap pretext cost L_RG (SPEC §4/§6, paper eq. 8): Smooth-L1
// (beta 1) between the predicted range gap of the target's best mode k*_T
// and ||p_T - p_j|| at future step 20, averaged over each target's scored
// pairs, then over targets (pretext_pair.h).
//
//   RangeGapCost cost(pairs, /*num_modes=*/6);
//   double value;
//   cost(out.pretext[0].value(), &value);   // (P, K): mode k at column k
#pragma once

#include <algorithm>
#include <type_traits>
#include <utility>
#include <vector>

#include <glog/logging.h>

#include "losses/pretext_pair.h"
#include "losses/scalar_part.h"
#include "losses/smooth_l1.h"

namespace ssli::losses {

class RangeGapCost final {
 public:
  static constexpr const char* kName = "range_gap";
  using Pair = RangeGapPair;

  // Every scored pair's mode is < num_modes.
  RangeGapCost(const std::vector<RangeGapPair>& pairs, int num_modes, double beta = kSmoothL1Beta)
      : num_pairs_(static_cast<int>(pairs.size())), num_modes_(num_modes), beta_(beta) {
    CHECK_GE(num_modes_, 1);
    CHECK_GT(beta_, 0.0);
    const std::vector<double> weights = PretextPairWeights(pairs);
    for (int p = 0; p < num_pairs_; ++p) {
      if (!IsScored(pairs[p])) continue;
      CHECK_LT(pairs[p].mode, num_modes_) << "pair " << p;
      terms_.push_back(
          {static_cast<int64_t>(p) * num_modes_ + pairs[p].mode, pairs[p].label, weights[p]});
    }
  }

  // rg: (num_pairs, num_modes) predicted range gaps, pair p's mode k at
  // rg[p * num_modes + k]. cost: one scalar. False iff an input or the cost
  // is not finite.
  template <typename T>
  bool operator()(const T* rg, T* cost) const {
    if (!AllFiniteScalars(rg, static_cast<int64_t>(num_pairs_) * num_modes_)) return false;
    T sum(0.0);
    for (const Term& term : terms_) {
      sum += T(term.weight) * SmoothL1(rg[term.index] - T(term.label), beta_);
    }
    *cost = sum;
    return IsFiniteScalar(*cost);
  }

  // The cost and its analytic gradient d_rg (num_pairs * num_modes,
  // overwritten), in double or float; agrees with operator() and its Jet
  // gradient (tests). False iff an input or the cost is not finite.
  template <typename T>
  bool Gradient(const T* rg, T* cost, T* d_rg) const {
    static_assert(std::is_floating_point_v<T>);
    if (!(*this)(rg, cost)) return false;
    std::fill(d_rg, d_rg + static_cast<int64_t>(num_pairs_) * num_modes_, T(0));
    for (const Term& term : terms_) {
      d_rg[term.index] = static_cast<T>(
          term.weight * SmoothL1Derivative(rg[term.index] - static_cast<T>(term.label), beta_));
    }
    return true;
  }

  int num_scored_pairs() const { return static_cast<int>(terms_.size()); }

 private:
  struct Term {
    int64_t index;  // into rg
    double label;
    double weight;  // PretextPairWeights
  };
  int num_pairs_;
  int num_modes_;
  double beta_;
  std::vector<Term> terms_;
};

}  // namespace ssli::losses
