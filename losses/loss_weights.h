// How the cost terms add up to the training loss (SPEC §6, paper eq. 4):
//   L_total = L_reg + L_cls + sum over enabled tasks of lambda_task * L_task,
// with L_reg / L_cls the main loss (TrajectoryRegressionCost,
// ModeConfidenceCost) and the tasks in PretextTask order
// (interact/pretext_tasks.h), each by its cost functor (pretext_costs.h). lambda = 1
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
//   weights.enabled[static_cast<int>(PretextTask::kRangeGap)] = true;   // + range-gap
//   double total = TotalLoss(weights, reg, cls, {rg, 0, 0, 0});
#pragma once

#include <array>
#include <string>

#include "interact/pretext_tasks.h"

namespace ssli::losses {

// The main loss terms L_reg and L_cls, which come before the pretext terms
// in every list of cost terms (CostTermNames(), the training log).
inline constexpr int kNumMainLossTerms = 2;
inline constexpr int kNumCostTerms = kNumMainLossTerms + interact::kNumPretextTasks;
// The position of pretext task `task`'s term among the cost terms.
constexpr int PretextTermIndex(interact::PretextTask task) {
  return kNumMainLossTerms + static_cast<int>(task);
}

struct LossWeights {
  // False with a message for a non-finite or negative lambda.
  bool IsValid(std::string* error) const;

  // Per pretext task (PretextTask order): whether its cost is part of the total.
  std::array<bool, interact::kNumPretextTasks> enabled = {};
  // lambda_task of each pretext cost.
  std::array<double, interact::kNumPretextTasks> lambda = Ones();

 private:
  static constexpr std::array<double, interact::kNumPretextTasks> Ones() {
    std::array<double, interact::kNumPretextTasks> ones{};
    for (double& v : ones) v = 1.0;
    return ones;
  }
};

// The total; the values of disabled tasks are ignored (may be anything).
double TotalLoss(const LossWeights& weights, double trajectory_regression, double mode_confidence,
                 const std::array<double, interact::kNumPretextTasks>& pretext);

// The cost functors' kName in the order above: "trajectory_regression",
// "mode_confidence", then each task's cost_name ("range_gap",
// "closest_distance", "direction_of_movement", "interaction_type").
const std::array<const char*, kNumCostTerms>& CostTermNames();

}  // namespace ssli::losses
