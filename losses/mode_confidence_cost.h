// The confidence half of the main loss (docs/design.md §6, LaneGCN PredLoss
// "cls_loss"): a max-margin hinge pushing the score of the best mode k*
// above every clearly worse mode. For an actor with a valid future whose
// best endpoint error is < kConfidenceErrorThreshold (2.0 m), each mode k
// whose endpoint error exceeds the best by > kConfidenceIgnoreGap (0.2 m)
// gives the term  max(0, margin - (cls[k*] - cls[k])),  margin
// kConfidenceMargin = 0.2.
//
// Normalisation (LaneGCN, our reading of §6): the sum of the terms is
// divided by the number of *active* terms -- those with
// cls[k*] - cls[k] < margin, LaneGCN's num_cls = mask.sum() -- not by the
// number of eligible (actor, mode) pairs; 0 when no term is active. The
// count is piecewise constant, so the derivative is that of sum / count with
// count fixed. All three comparisons are strict, as in LaneGCN. The
// predicted positions only select k* and the eligible modes: the cost has no
// derivative with respect to `reg`.
//
// A row-cost term (row_cost.h) on the scores: one row per active hinge
// term, reading cls[k*] and cls[k]. Select() takes the decisions (k*, the
// eligible modes, the active terms) on the values.
//
//   ModeConfidenceCost cost(truth, /*num_modes=*/6);
//   double value;
//   cost(reg_values, cls_values, &value);
//   Var<float> loss = RowCostLoss(cost, cost.Select(best, out.reg.value(), out.cls.value()),
//                                 out.cls);   // training
#pragma once

#include <utility>
#include <vector>

#include "losses/best_mode.h"
#include "losses/future_truth.h"
#include "losses/row_cost.h"

namespace ssli::losses {

inline constexpr double kConfidenceMargin = 0.2;          // LaneGCN config["mgn"]
inline constexpr double kConfidenceErrorThreshold = 2.0;  // metres, config["cls_th"]
inline constexpr double kConfidenceIgnoreGap = 0.2;       // metres, config["cls_ignore"]

class ModeConfidenceCost final {
 public:
  static constexpr const char* kName = "mode_confidence";
  static constexpr int kRowSize = 2;

  // An active hinge term of actor i: cls[input[0]] is the score of k*_i,
  // cls[input[1]] that of the worse mode k.
  struct Row {
    int64_t input[kRowSize];
    double weight;  // 1 / #active terms of the batch
  };
  using Selection = RowSelection<Row>;

  ModeConfidenceCost(FutureTruth truth, int num_modes, double margin = kConfidenceMargin,
                     double error_threshold = kConfidenceErrorThreshold,
                     double ignore_gap = kConfidenceIgnoreGap)
      : truth_(std::move(truth)),
        num_modes_(num_modes),
        margin_(margin),
        error_threshold_(error_threshold),
        ignore_gap_(ignore_gap) {
    CHECK_GE(num_modes_, 1);
  }

  // The active hinge terms; count = their number. best: FindBestModes on
  // the same truth, num_modes and reg; reg, cls as in operator(). The
  // active test takes the score gap in S (so a float tape decides on its
  // float values).
  template <typename S>
  Selection Select(const std::vector<BestMode>& best, const S* reg, const S* cls) const {
    CHECK_EQ(static_cast<int>(best.size()), truth_.num_actors());
    Selection selection;
    std::vector<double> errors(num_modes_);
    for (int i = 0; i < truth_.num_actors(); ++i) {
      const int k_star = best[i].mode;
      if (k_star < 0 || !(best[i].endpoint_error < error_threshold_)) continue;
      EndpointErrors(truth_, num_modes_, reg, i, best[i].last_step, errors.data());
      const int64_t row = static_cast<int64_t>(i) * num_modes_;
      for (int k = 0; k < num_modes_; ++k) {
        if (!(errors[k] - errors[k_star] > ignore_gap_)) continue;
        if (!(ScalarPart(cls[row + k_star] - cls[row + k]) < margin_)) continue;
        selection.rows.push_back({{row + k_star, row + k}, 0.0});
      }
    }
    selection.count = static_cast<int64_t>(selection.rows.size());
    for (Row& r : selection.rows) r.weight = 1.0 / static_cast<double>(selection.count);
    return selection;
  }

  // The row's cost: weight * (margin - (cls[k*] - cls[k])).
  template <typename S>
  bool operator()(const Row& row, const S* scores, S* cost) const {
    *cost = S(row.weight) * (S(margin_) - (scores[0] - scores[1]));
    return IsFiniteScalar(*cost);
  }

  // The whole batch: reg: (num_actors, num_modes * num_steps * 2), layout
  // RegIndex(); cls: (num_actors, num_modes) scores, mode k at column k.
  // cost: one scalar. False iff an input or the cost is not finite.
  template <typename S>
  bool operator()(const S* reg, const S* cls, S* cost) const {
    // A non-finite input makes comparisons false and would hide as a zero cost.
    const int64_t n = truth_.num_actors();
    if (!AllFiniteScalars(reg, n * num_modes_ * truth_.num_steps() * 2) ||
        !AllFiniteScalars(cls, n * num_modes_)) {
      return false;
    }
    return SumRows(*this, Select(FindBestModes(truth_, num_modes_, reg), reg, cls), cls, cost);
  }

  const FutureTruth& truth() const { return truth_; }
  int num_modes() const { return num_modes_; }

 private:
  FutureTruth truth_;
  int num_modes_;
  double margin_;
  double error_threshold_;
  double ignore_gap_;
};

}  // namespace ssli::losses
