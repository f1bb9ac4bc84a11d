// The regression half of the main loss (docs/design.md §6, LaneGCN PredLoss
// "reg_loss"): Smooth-L1 (beta 1) between the best mode k* of each actor and
// its ground truth, over the actor's valid future steps, summed over x and y,
// for every actor of the batch with a valid future.
//
// Normalisation (our reading of §6 "normalised by counts", which is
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
// step (its `max_last > 1.0` test); §6 says "all actors with a valid
// future", and so do we.
//
// A row-cost term (row_cost.h): one row per valid (actor, step), reading
// the (x, y) of the actor's best mode at that step.
//
//   TrajectoryRegressionCost cost(truth, /*num_modes=*/6);
//   double value;
//   cost(reg_values, &value);   // reg: (N, K*T*2), see RegIndex in best_mode.h
//   Var<float> loss = RowCostLoss(cost, cost.Select(best), out.reg);   // training
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include "losses/best_mode.h"
#include "losses/future_truth.h"
#include "losses/row_cost.h"
#include "losses/smooth_l1.h"

namespace ssli::losses {

class TrajectoryRegressionCost final {
 public:
  static constexpr const char* kName = "trajectory_regression";
  static constexpr int kRowSize = 2;

  // A valid step t of actor i: reg[input] is the (x, y) of mode k*_i at t.
  struct Row {
    int64_t input[kRowSize];
    double x, y;    // the ground truth at (i, t)
    double weight;  // 1 / #valid (actor, step) pairs of the batch
  };
  using Selection = RowSelection<Row>;

  TrajectoryRegressionCost(FutureTruth truth, int num_modes, double beta = kSmoothL1Beta)
      : truth_(std::move(truth)), num_modes_(num_modes), beta_(beta) {
    CHECK_GE(num_modes_, 1);
    CHECK_GT(beta_, 0.0);
  }

  // The rows of the actors' best modes (FindBestModes on the same truth and
  // num_modes); count = the valid (actor, step) pairs.
  Selection Select(const std::vector<BestMode>& best) const {
    CHECK_EQ(static_cast<int>(best.size()), truth_.num_actors());
    Selection selection;
    selection.count = truth_.num_valid_steps();
    const double weight = 1.0 / static_cast<double>(std::max<int64_t>(selection.count, 1));
    for (int i = 0; i < truth_.num_actors(); ++i) {
      if (best[i].mode < 0) continue;
      for (int t = 0; t <= best[i].last_step; ++t) {
        if (!truth_.valid(i, t)) continue;
        const int64_t o = RegIndex(i, best[i].mode, t, num_modes_, truth_.num_steps());
        selection.rows.push_back({{o, o + 1}, truth_.x(i, t), truth_.y(i, t), weight});
      }
    }
    return selection;
  }

  // The row's cost: weight * (SmoothL1(x - gx) + SmoothL1(y - gy)).
  template <typename S>
  bool operator()(const Row& row, const S* xy, S* cost) const {
    *cost = S(row.weight) * (SmoothL1(xy[0] - S(row.x), beta_) + SmoothL1(xy[1] - S(row.y), beta_));
    return IsFiniteScalar(*cost);
  }

  // The whole batch: reg: (num_actors, num_modes * num_steps * 2) predicted
  // positions, layout RegIndex(). cost: one scalar. False iff an input or
  // the cost is not finite.
  template <typename S>
  bool operator()(const S* reg, S* cost) const {
    const int64_t n =
        static_cast<int64_t>(truth_.num_actors()) * num_modes_ * truth_.num_steps() * 2;
    if (!AllFiniteScalars(reg, n)) return false;
    return SumRows(*this, Select(FindBestModes(truth_, num_modes_, reg)), reg, cost);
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
