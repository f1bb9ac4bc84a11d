#include "losses/loss_weights.h"

#include <cmath>

#include "losses/mode_confidence_cost.h"
#include "losses/trajectory_regression_cost.h"

namespace ssli::losses {

bool LossWeights::IsValid(std::string* error) const {
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    if (!(std::isfinite(lambda[t]) && lambda[t] >= 0)) {
      *error = "LossWeights.lambda[" + std::to_string(t) + "] (" +
               interact::kPretextTasks[t].cost_name + ") = " + std::to_string(lambda[t]) +
               ": must be finite and >= 0";
      return false;
    }
  }
  return true;
}

double TotalLoss(const LossWeights& weights, double trajectory_regression, double mode_confidence,
                 const std::array<double, interact::kNumPretextTasks>& pretext) {
  double total = trajectory_regression + mode_confidence;
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    if (weights.enabled[t]) total += weights.lambda[t] * pretext[t];
  }
  return total;
}

const std::array<const char*, kNumCostTerms>& CostTermNames() {
  static constexpr std::array<const char*, kNumCostTerms> kNames = [] {
    std::array<const char*, kNumCostTerms> names{TrajectoryRegressionCost::kName,
                                                 ModeConfidenceCost::kName};
    static_assert(kNumMainLossTerms == 2, "one name per main loss term");
    for (const interact::PretextTaskInfo& task : interact::kPretextTasks) {
      names[PretextTermIndex(task.task)] = task.cost_name;
    }
    return names;
  }();
  return kNames;
}

}  // namespace ssli::losses
