// The confidence half of the main loss (SPEC §6, LaneGCN PredLoss
// "cls_loss"): a max-margin hinge pushing the score of the best mode k*
// above every clearly worse mode. For an actor with a valid future whose
// best endpoint error is < kConfidenceErrorThreshold (2.0 m), each mode k
// whose endpoint error exceeds the best by > kConfidenceIgnoreGap (0.2 m)
// gives the term  max(0, margin - (cls[k*] - cls[k])),  margin
// kConfidenceMargin = 0.2.
//
// Normalisation (LaneGCN, our reading of SPEC §6): the sum of the terms is
// divided by the number of *active* terms -- those with
// cls[k*] - cls[k] < margin, LaneGCN's num_cls = mask.sum() -- not by the
// number of eligible (actor, mode) pairs; 0 when no term is active. The
// count is piecewise constant, so the derivative is that of sum / count with
// count fixed. All three comparisons are strict, as in LaneGCN. The
// predicted positions only select k* and the eligible modes: the cost has no
// derivative with respect to `reg`.
//
//   ModeConfidenceCost cost(truth, /*num_modes=*/6);
//   double value;
//   cost(reg_values, cls_values, &value);
#pragma once

#include <algorithm>
#include <type_traits>
#include <utility>
#include <vector>

#include "losses/best_mode.h"
#include "losses/future_truth.h"

namespace ssli::losses {

inline constexpr double kConfidenceMargin = 0.2;          // LaneGCN config["mgn"]
inline constexpr double kConfidenceErrorThreshold = 2.0;  // metres, config["cls_th"]
inline constexpr double kConfidenceIgnoreGap = 0.2;       // metres, config["cls_ignore"]

class ModeConfidenceCost final {
 public:
  static constexpr const char* kName = "mode_confidence";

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

  // reg: (num_actors, num_modes * num_steps * 2), layout RegIndex(); cls:
  // (num_actors, num_modes) scores, mode k at column k. cost: one scalar.
  // False iff an input or the cost is not finite.
  template <typename T>
  bool operator()(const T* reg, const T* cls, T* cost) const {
    // A non-finite input makes comparisons false and would hide as a zero cost.
    const int64_t n = truth_.num_actors();
    if (!AllFiniteScalars(reg, n * num_modes_ * truth_.num_steps() * 2) ||
        !AllFiniteScalars(cls, n * num_modes_)) {
      return false;
    }
    std::vector<double> errors(num_modes_);
    T sum(0.0);
    int count = 0;
    for (int i = 0; i < truth_.num_actors(); ++i) {
      const int last = truth_.last_valid_step(i);
      if (last < 0) continue;
      EndpointErrors(truth_, num_modes_, reg, i, last, errors.data());
      int best = 0;
      for (int k = 1; k < num_modes_; ++k) {
        if (errors[k] < errors[best]) best = k;
      }
      if (!(errors[best] < error_threshold_)) continue;
      const T& best_score = cls[static_cast<int64_t>(i) * num_modes_ + best];
      for (int k = 0; k < num_modes_; ++k) {
        if (!(errors[k] - errors[best] > ignore_gap_)) continue;
        const T gap = best_score - cls[static_cast<int64_t>(i) * num_modes_ + k];
        if (!(ScalarPart(gap) < margin_)) continue;
        sum += T(margin_) - gap;
        ++count;
      }
    }
    *cost = count > 0 ? sum / T(static_cast<double>(count)) : T(0.0);
    return IsFiniteScalar(*cost);
  }

  // The cost and its analytic gradient d_cls (num_actors * num_modes,
  // overwritten): -1/count on k* and +1/count on the other mode of each
  // active term (d cost / d reg is zero). In double or float; agrees with
  // operator() and its Jet gradient (tests). False iff an input or the cost
  // is not finite.
  template <typename T>
  bool Gradient(const T* reg, const T* cls, T* cost, T* d_cls) const {
    static_assert(std::is_floating_point_v<T>);
    if (!(*this)(reg, cls, cost)) return false;
    std::fill(d_cls, d_cls + static_cast<int64_t>(truth_.num_actors()) * num_modes_, T(0));
    std::vector<std::pair<int64_t, int64_t>> active;  // (k* column, other column)
    std::vector<double> errors(num_modes_);
    for (int i = 0; i < truth_.num_actors(); ++i) {
      const int last = truth_.last_valid_step(i);
      if (last < 0) continue;
      EndpointErrors(truth_, num_modes_, reg, i, last, errors.data());
      int best = 0;
      for (int k = 1; k < num_modes_; ++k) {
        if (errors[k] < errors[best]) best = k;
      }
      if (!(errors[best] < error_threshold_)) continue;
      const int64_t row = static_cast<int64_t>(i) * num_modes_;
      for (int k = 0; k < num_modes_; ++k) {
        if (!(errors[k] - errors[best] > ignore_gap_)) continue;
        if (!(static_cast<double>(cls[row + best] - cls[row + k]) < margin_)) continue;
        active.emplace_back(row + best, row + k);
      }
    }
    const double scale = active.empty() ? 0.0 : 1.0 / static_cast<double>(active.size());
    for (const auto& [best_column, other_column] : active) {
      d_cls[best_column] = static_cast<T>(d_cls[best_column] - scale);
      d_cls[other_column] = static_cast<T>(d_cls[other_column] + scale);
    }
    return true;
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
