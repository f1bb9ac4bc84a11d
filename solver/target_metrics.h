// The validation numbers the trainer prints and checkpoints by: the
// target agents' minADE_6, minFDE_6, MR_6 and minFDE_1 over a set of scene
// forecasts (predict.h), with SPEC §7's definitions (argoverse-api):
// modes sorted by probability (stable), the top K kept; the chosen mode is
// the one with the smallest FDE (the first in probability order on a tie),
// minADE is that mode's ADE; a miss is minFDE > 2.0 m (strict); K = 1 is
// the most probable mode. With missing ground truth, FDE is taken at the
// target's last valid future step and ADE over its valid steps (SPEC §1);
// a target without a valid future step is not counted. metrics/ has the
// full set (`ssli eval`); this is the subset training needs, without the
// dependency.
//
//   TargetMetricsAccumulator acc;
//   for (const ScenePrediction& p : predictions) acc.Add(p);
//   TargetMetrics m = acc.Result();   // m.min_fde_6, m.miss_rate_6, ...
#pragma once

#include <limits>
#include <string>

#include "solver/predict.h"

namespace ssli::solver {

inline constexpr double kMissThreshold = 2.0;  // metres (SPEC §7)

struct TargetMetrics {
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

// The displacement of one actor's forecast: with `k` modes kept, the chosen
// mode's ADE and FDE; false if the actor has no valid future step.
bool ActorMinDisplacement(const PredictedActor& actor, int k, double* ade, double* fde);

class TargetMetricsAccumulator {
 public:
  // Adds the scene's target (actors[0]); a scene without actors or whose
  // target has no valid future step is skipped. A scene whose forecast is
  // not finite counts in `non_finite` (and makes the means NaN).
  void Add(const ScenePrediction& scene);
  // Adds one target's values, as Add() computes them (for sums over
  // targets scored elsewhere, e.g. on other ranks).
  void AddTarget(bool finite, double min_ade_6, double min_fde_6, double min_fde_1);
  TargetMetrics Result() const;

 private:
  int count_ = 0;
  int non_finite_ = 0;
  double ade_6_ = 0, fde_6_ = 0, misses_6_ = 0, fde_1_ = 0;
};

}  // namespace ssli::solver
