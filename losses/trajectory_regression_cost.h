// The regression half of the main loss (SPEC §6, LaneGCN PredLoss
// "reg_loss"): Smooth-L1 (beta 1) between the best mode k* of each actor and
// its ground truth, over the actor's valid future steps, summed over x and y,
// for every actor of the batch with a valid future.
//
// Normalisation (our reading of SPEC §6 "normalised by counts", which is
// LaneGCN's): LaneGCN sums nn.SmoothL1Loss(reduction="sum") over
// reg[has_preds] -- an (n, 2) selection, so both coordinates of every valid
// (actor, step) -- and divides by num_reg = has_preds.sum(), the number of
// valid (actor, step) pairs, not of coordinates. So
//   cost = sum_{i, t valid} [SmoothL1(dx) + SmoothL1(dy)] / #valid (i, t),
// and 0 for a batch without any valid step (LaneGCN's 0 / (0 + 1e-10)).
// k* is piecewise constant in the predictions; no derivative flows through
// the selection (as in LaneGCN, whose argmin carries no gradient).
//
// LaneGCN also drops an actor whose only valid step is the first future
// step (its `max_last > 1.0` test); SPEC §6 says "all actors with a valid
// future", and so do we.
//
//   TrajectoryRegressionCost cost(truth, /*num_modes=*/6);
//   double value;
//   cost(reg_values, &value);   // reg: (N, K*T*2), see RegIndex in best_mode.h
#pragma once

#include <algorithm>
#include <type_traits>
#include <utility>

#include "losses/best_mode.h"
#include "losses/future_truth.h"
#include "losses/smooth_l1.h"

namespace ssli::losses {

class TrajectoryRegressionCost final {
 public:
  static constexpr const char* kName = "trajectory_regression";

  TrajectoryRegressionCost(FutureTruth truth, int num_modes, double beta = kSmoothL1Beta)
      : truth_(std::move(truth)), num_modes_(num_modes), beta_(beta) {
    CHECK_GE(num_modes_, 1);
    CHECK_GT(beta_, 0.0);
  }

  // reg: (num_actors, num_modes * num_steps * 2) predicted positions, layout
  // RegIndex(). cost: one scalar. False iff an input or the cost is not
  // finite.
  template <typename T>
  bool operator()(const T* reg, T* cost) const {
    const int64_t n =
        static_cast<int64_t>(truth_.num_actors()) * num_modes_ * truth_.num_steps() * 2;
    if (!AllFiniteScalars(reg, n)) return false;
    const std::vector<BestMode> best = FindBestModes(truth_, num_modes_, reg);
    T sum(0.0);
    for (int i = 0; i < truth_.num_actors(); ++i) {
      if (best[i].mode < 0) continue;
      for (int t = 0; t <= best[i].last_step; ++t) {
        if (!truth_.valid(i, t)) continue;
        const int64_t o = RegIndex(i, best[i].mode, t, num_modes_, truth_.num_steps());
        sum += SmoothL1(reg[o] - T(truth_.x(i, t)), beta_) +
               SmoothL1(reg[o + 1] - T(truth_.y(i, t)), beta_);
      }
    }
    const int64_t count = truth_.num_valid_steps();
    *cost = count > 0 ? sum / T(static_cast<double>(count)) : T(0.0);
    return IsFiniteScalar(*cost);
  }

  // The cost and its analytic gradient d_reg (same shape as reg,
  // overwritten), in double or float: the seed of a backward pass from the
  // header's regression output. Agrees with operator() and with its Jet
  // gradient (tests). False iff an input or the cost is not finite.
  template <typename T>
  bool Gradient(const T* reg, T* cost, T* d_reg) const {
    static_assert(std::is_floating_point_v<T>);
    if (!(*this)(reg, cost)) return false;
    const int64_t n =
        static_cast<int64_t>(truth_.num_actors()) * num_modes_ * truth_.num_steps() * 2;
    std::fill(d_reg, d_reg + n, T(0));
    const int64_t count = truth_.num_valid_steps();
    if (count == 0) return true;
    const double scale = 1.0 / static_cast<double>(count);
    const std::vector<BestMode> best = FindBestModes(truth_, num_modes_, reg);
    for (int i = 0; i < truth_.num_actors(); ++i) {
      if (best[i].mode < 0) continue;
      for (int t = 0; t <= best[i].last_step; ++t) {
        if (!truth_.valid(i, t)) continue;
        const int64_t o = RegIndex(i, best[i].mode, t, num_modes_, truth_.num_steps());
        d_reg[o] = static_cast<T>(
            scale * SmoothL1Derivative(reg[o] - static_cast<T>(truth_.x(i, t)), beta_));
        d_reg[o + 1] = static_cast<T>(
            scale * SmoothL1Derivative(reg[o + 1] - static_cast<T>(truth_.y(i, t)), beta_));
      }
    }
    return true;
  }

  // The normaliser: valid (actor, step) pairs of the batch.
  int64_t num_terms() const { return truth_.num_valid_steps(); }
  const FutureTruth& truth() const { return truth_; }
  int num_modes() const { return num_modes_; }

 private:
  FutureTruth truth_;
  int num_modes_;
  double beta_;
};

}  // namespace ssli::losses
