// Displacement metrics per agent class (beyond the paper, SPEC §7: the
// paper evaluates vehicles only; SUMO scenes also hold trucks, buses,
// bicycles and pedestrians). For each class: minADE_1, minFDE_1, minADE_6,
// minFDE_6 and MR_6 (SPEC §7, the same EvaluateAgentDisplacement the target
// metrics use) over every agent of that class, and the same over the target
// agents of that class.
//
// Which agents count: every agent with predictions (SceneForecast::agents;
// metrics/eval_cache_forecast.h leaves unpredicted actor rows out) and at
// least one valid ground-truth step within the horizon. An agent with a
// partially valid future counts, scored at its last valid step (FDE) and
// over its valid steps (ADE) -- SPEC §1's LaneGCN rule, exactly as the
// target metrics and i-minFDE_6 treat interacting agents. Such agents are
// also counted apart (partial_future) so their share is visible; agents
// without any valid step are counted as unevaluated and enter no mean.
//
// Per scene (SceneMetrics::per_class) the class sums are kept so that every
// aggregate traces back to scenes; AddSceneClasses sums them into a
// PerClassMetrics (MetricsReport::per_class and per_class_curated).
//
//   std::vector<ssli::metrics::SceneClassMetrics> classes =
//       ssli::metrics::CollectClassMetrics(scene, choice1, choice6, options.horizon);
//   ssli::metrics::PerClassMetrics all;
//   ssli::metrics::AddSceneClasses(classes, target_class, target_k1, target_k6, &all);
//   std::cout << all[ssli::io::AgentClass::kPedestrian].k6.MinFde();
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "io/scene.h"
#include "metrics/displacement.h"
#include "metrics/forecast.h"

namespace ssli::metrics {

// The agents of one class in one scene.
struct SceneClassMetrics {
  io::AgentClass agent_class = io::AgentClass::kUnknown;
  int unevaluated = 0;       // predicted, but no valid ground-truth step within the horizon
  int partial_future = 0;    // evaluated with fewer than `horizon` valid steps
  DisplacementMeans k1, k6;  // the evaluated agents (k1.count() == k6.count())

  int agents() const { return k6.count() + unevaluated; }  // agents with predictions
};

// One entry per class that has an agent in `scene`, in AgentClass order.
// choice1[i] / choice6[i] are EvaluateAgentDisplacement of agent i for
// K = 1 / K = 6 (CHECKed to be one per agent).
std::vector<SceneClassMetrics> CollectClassMetrics(const SceneForecast& scene,
                                                   const std::vector<AgentDisplacement>& choice1,
                                                   const std::vector<AgentDisplacement>& choice6,
                                                   int horizon);

// One class over a set of scenes.
struct ClassSetMetrics {
  int64_t unevaluated = 0;
  int64_t partial_future = 0;
  DisplacementMeans k1, k6;                // every evaluated agent of the class
  DisplacementMeans target_k1, target_k6;  // the evaluated targets of the class

  int64_t agents() const { return k6.count() + unevaluated; }
};

// Ordered by AgentClass; a class appears once a scene added has an agent of
// it (or a target of it).
using PerClassMetrics = std::map<io::AgentClass, ClassSetMetrics>;

// Adds one scene's classes and its target (class target_class, evaluated
// iff target_k6.evaluated) to *set.
void AddSceneClasses(const std::vector<SceneClassMetrics>& classes, io::AgentClass target_class,
                     const AgentDisplacement& target_k1, const AgentDisplacement& target_k6,
                     PerClassMetrics* set);

}  // namespace ssli::metrics
