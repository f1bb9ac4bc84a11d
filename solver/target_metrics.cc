#include "solver/target_metrics.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

namespace ssli::solver {

std::string TargetMetrics::ToString() const {
  char buffer[200];
  std::snprintf(buffer, sizeof(buffer),
                "minFDE_6 %.3f m  MR_6 %.1f %%  minADE_6 %.3f m  minFDE_1 %.3f "
                "m  (%d targets",
                min_fde_6, 100.0 * miss_rate_6, min_ade_6, min_fde_1, count);
  std::string s = buffer;
  if (non_finite > 0) s += ", " + std::to_string(non_finite) + " non-finite";
  return s + ")";
}

bool ActorMinDisplacement(const PredictedActor& actor, int k, double* ade, double* fde) {
  CHECK_GE(k, 1);
  CHECK_EQ(actor.probabilities.size(), actor.modes.size());
  int last = -1, valid = 0;
  for (int t = 0; t < kFutureSteps; ++t) {
    if (actor.truth_valid[t]) last = t, ++valid;
  }
  if (last < 0 || actor.modes.empty()) return false;
  // Probability order, stable: equal probabilities keep the branch order.
  std::vector<int> order(actor.modes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return actor.probabilities[a] > actor.probabilities[b]; });
  order.resize(std::min<size_t>(order.size(), k));
  bool first = true;
  for (int m : order) {
    const CityTrajectory& mode = actor.modes[m];
    const double mode_fde = (mode[last] - actor.truth[last]).norm();
    if (!first && !(mode_fde < *fde)) continue;
    first = false;
    *fde = mode_fde;
    double sum = 0;
    for (int t = 0; t < kFutureSteps; ++t) {
      if (actor.truth_valid[t]) sum += (mode[t] - actor.truth[t]).norm();
    }
    *ade = sum / valid;
  }
  return true;
}

void TargetMetricsAccumulator::Add(const ScenePrediction& scene) {
  if (scene.actors.empty()) return;
  double ade6, fde6, ade1, fde1;
  if (!ActorMinDisplacement(scene.actors[0], 6, &ade6, &fde6)) return;
  CHECK(ActorMinDisplacement(scene.actors[0], 1, &ade1, &fde1));
  AddTarget(scene.finite, ade6, fde6, fde1);
}

void TargetMetricsAccumulator::AddTarget(bool finite, double ade6, double fde6, double fde1) {
  ++count_;
  if (!finite) ++non_finite_;
  ade_6_ += ade6;
  fde_6_ += fde6;
  misses_6_ += fde6 > kMissThreshold ? 1.0 : 0.0;
  fde_1_ += fde1;
}

TargetMetrics TargetMetricsAccumulator::Result() const {
  TargetMetrics m;
  m.count = count_;
  m.non_finite = non_finite_;
  if (count_ == 0 || non_finite_ > 0) return m;
  m.min_ade_6 = ade_6_ / count_;
  m.min_fde_6 = fde_6_ / count_;
  m.miss_rate_6 = misses_6_ / count_;
  m.min_fde_1 = fde_1_ / count_;
  return m;
}

}  // namespace ssli::solver
