// The validation the commands train with (`ssli train`, `ssli ablate`) and
// `ssli sensitivity` reports: the target agents' minADE_6, minFDE_6, MR_6
// and minFDE_1 over a set of scene forecasts, computed by
// metrics/displacement (SPEC §7: top K by probability, the mode with the
// smallest FDE, a miss is minFDE > 2.0 m; missing ground truth as SPEC §1).
// A scene whose target has no valid future step (or no modes) is not
// scored; a target in a scene with a non-finite forecast is counted in
// `non_finite` and makes every mean NaN.
//
//   TargetValidation validation;
//   std::vector<double> values;
//   for (const ScenePrediction& p : predictions) validation.ScoreScene(p, &values);
//   ValidationMetrics m = validation.Summarize(values);   // m.min_fde_6, ...
#pragma once

#include <vector>

#include "metrics/forecast.h"
#include "solver/predict.h"
#include "solver/validation_scorer.h"

namespace ssli::study {

class TargetValidation final : public solver::ValidationScorer {
 public:
  // Per target: finite (1 or 0), minADE_6, minFDE_6, miss_6 (1 or 0), minFDE_1.
  static constexpr int kValuesPerTarget = 5;

  int values_per_target() const override { return kValuesPerTarget; }
  void ScoreScene(const solver::ScenePrediction& scene, std::vector<double>* values) const override;
  solver::ValidationMetrics Summarize(const std::vector<double>& values) const override;
};

// A process-wide instance (the scorer holds no state), e.g. for
// NetTrainingOptions::validation.
const solver::ValidationScorer* TargetValidationScorer();

// A predicted actor as metrics/ sees it: its modes (branch order), their
// probabilities and the ground truth, all in city coordinates.
metrics::AgentForecast PredictedActorForecast(const solver::PredictedActor& actor);

}  // namespace ssli::study
