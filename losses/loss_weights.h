// How the cost terms add up to the training loss (SPEC §6, paper eq. 4):
//   L_total = L_reg + L_cls + sum over enabled tasks of lambda_task * L_task,
// with L_reg / L_cls the main loss (TrajectoryRegressionCost,
// ModeConfidenceCost) and the tasks in nets' PretextTask order: range gap,
// closest distance, direction of movement, type of interaction. lambda = 1
// by default (paper §V-C). In a backward pass, a task's sweep is seeded
// with its lambda.
//
// Beyond the paper, a network with learned task weights
// (nets::TaskWeighting::kUncertainty, Kendall et al. 2018) turns each
// enabled task's term into exp(-s_t) lambda_t L_task + s_t with s_t a
// network parameter; that total is nets::SsliNet::PretextTotal(), and
// TotalLoss() below is the fixed-weight one.
//
//   LossWeights weights;
//   weights.enabled = {true, false, false, false};      // + range-gap
//   double total = TotalLoss(weights, reg, cls, {rg, 0, 0, 0});
#pragma once

#include <array>
#include <string>

namespace ssli::losses {

inline constexpr int kNumPretextCosts = 4;

struct LossWeights {
  // False with a message for a non-finite or negative lambda.
  bool IsValid(std::string* error) const;

  // Per pretext task (rg, cd, dm, ti): whether its cost is part of the total.
  std::array<bool, kNumPretextCosts> enabled = {false, false, false, false};
  // lambda_task of each pretext cost.
  std::array<double, kNumPretextCosts> lambda = {1.0, 1.0, 1.0, 1.0};
};

// The total; the values of disabled tasks are ignored (may be anything).
double TotalLoss(const LossWeights& weights, double trajectory_regression, double mode_confidence,
                 const std::array<double, kNumPretextCosts>& pretext);

// The six cost functors' kName in the order above: "trajectory_regression",
// "mode_confidence", "range_gap", "closest_distance",
// "direction_of_movement", "interaction_type".
const std::array<const char*, 2 + kNumPretextCosts>& CostTermNames();

}  // namespace ssli::losses
