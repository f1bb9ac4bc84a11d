// How the trainer scores its validation set (NetTrainingOptions::validation).
// The metric definitions live in metrics/ (SPEC §7) and the scorer the
// commands use is built on them in study/ (study/target_validation.h), so
// solver/ holds the training loop and not a second copy of the metrics.
//
// The trainer predicts the validation scenes (under mpirun each rank a
// contiguous run of whole batches, predict.h), asks the scorer for each
// scene's numbers, gathers them in record order on every rank and asks the
// scorer to summarise them: the metrics equal a single process's.
//
//   NetTrainingOptions options;
//   options.val_cache = "val/dataset.cache";
//   options.validation = TargetValidationScorer();  // study/target_validation.h

#pragma once

#include <limits>
#include <string>
#include <vector>

#include "solver/predict.h"

namespace ssli::solver {

// What the trainer prints, logs ("val" in train_log.jsonl) and keeps the
// best checkpoint by (min_fde_6).
struct ValidationMetrics {
  int count = 0;       // targets evaluated
  int non_finite = 0;  // of them, in scenes with a non-finite forecast: then every mean is NaN
  double min_ade_6 = std::numeric_limits<double>::quiet_NaN();
  double min_fde_6 = std::numeric_limits<double>::quiet_NaN();
  double miss_rate_6 = std::numeric_limits<double>::quiet_NaN();  // fraction, 0..1
  double min_fde_1 = std::numeric_limits<double>::quiet_NaN();

  // "minFDE_6 1.234 m  MR_6 12.3 %  minADE_6 0.567 m  minFDE_1 3.21 m  (n targets)",
  // with ", k non-finite" in the parenthesis when there are any.
  std::string ToString() const;
};

class ValidationScorer {
 public:
  virtual ~ValidationScorer() = default;
  // How many numbers ScoreScene appends per scored target (>= 1).
  virtual int values_per_target() const = 0;
  // Appends the numbers of `scene`'s target (values_per_target() of them)
  // to *values, or nothing when the scene's target is not scored.
  virtual void ScoreScene(const ScenePrediction& scene, std::vector<double>* values) const = 0;
  // The metrics of the targets whose numbers `values` concatenates, in
  // record order.
  virtual ValidationMetrics Summarize(const std::vector<double>& values) const = 0;
};

}  // namespace ssli::solver
