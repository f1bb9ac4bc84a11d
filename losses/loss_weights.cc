#include "losses/loss_weights.h"

#include <cmath>

#include "losses/closest_distance_cost.h"
#include "losses/direction_of_movement_cost.h"
#include "losses/interaction_type_cost.h"
#include "losses/mode_confidence_cost.h"
#include "losses/range_gap_cost.h"
#include "losses/trajectory_regression_cost.h"
#include "nets/net_config.h"

namespace ssli::losses {

static_assert(kNumPretextCosts == nets::kNumPretextTasks, "one pretext cost per nets::PretextTask");

bool LossWeights::IsValid(std::string* error) const {
  for (int t = 0; t < kNumPretextCosts; ++t) {
    if (!(std::isfinite(lambda[t]) && lambda[t] >= 0)) {
      *error = "LossWeights.lambda[" + std::to_string(t) + "] (" + CostTermNames()[2 + t] +
               ") = " + std::to_string(lambda[t]) + ": must be finite and >= 0";
      return false;
    }
  }
  return true;
}

double TotalLoss(const LossWeights& weights, double trajectory_regression, double mode_confidence,
                 const std::array<double, kNumPretextCosts>& pretext) {
  double total = trajectory_regression + mode_confidence;
  for (int t = 0; t < kNumPretextCosts; ++t) {
    if (weights.enabled[t]) total += weights.lambda[t] * pretext[t];
  }
  return total;
}

const std::array<const char*, 2 + kNumPretextCosts>& CostTermNames() {
  static constexpr std::array<const char*, 2 + kNumPretextCosts> kNames = {
      TrajectoryRegressionCost::kName, ModeConfidenceCost::kName,      RangeGapCost::kName,
      ClosestDistanceCost::kName,      DirectionOfMovementCost::kName, InteractionTypeCost::kName};
  return kNames;
}

}  // namespace ssli::losses
