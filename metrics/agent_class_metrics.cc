#include "metrics/agent_class_metrics.h"

#include <glog/logging.h>

namespace ssli::metrics {

std::vector<SceneClassMetrics> CollectClassMetrics(const SceneForecast& scene,
                                                   const std::vector<AgentDisplacement>& choice1,
                                                   const std::vector<AgentDisplacement>& choice6,
                                                   int horizon) {
  CHECK_EQ(choice1.size(), scene.agents.size());
  CHECK_EQ(choice6.size(), scene.agents.size());
  std::map<io::AgentClass, SceneClassMetrics> by_class;
  for (size_t i = 0; i < scene.agents.size(); ++i) {
    const io::AgentClass cls = scene.agents[i].agent_class;
    SceneClassMetrics& c = by_class[cls];
    c.agent_class = cls;
    // Both choices see the same ground truth, so both or neither are evaluated.
    CHECK_EQ(choice1[i].evaluated, choice6[i].evaluated);
    if (!choice6[i].evaluated) {
      ++c.unevaluated;
      continue;
    }
    c.k1.Add(choice1[i]);
    c.k6.Add(choice6[i]);
    if (choice6[i].num_valid_steps < horizon) ++c.partial_future;
  }
  std::vector<SceneClassMetrics> out;
  out.reserve(by_class.size());
  for (auto& [cls, c] : by_class) out.push_back(std::move(c));
  return out;
}

void AddSceneClasses(const std::vector<SceneClassMetrics>& classes, io::AgentClass target_class,
                     const AgentDisplacement& target_k1, const AgentDisplacement& target_k6,
                     PerClassMetrics* set) {
  CHECK(set != nullptr);
  for (const SceneClassMetrics& c : classes) {
    ClassSetMetrics& s = (*set)[c.agent_class];
    s.unevaluated += c.unevaluated;
    s.partial_future += c.partial_future;
    s.k1.Merge(c.k1);
    s.k6.Merge(c.k6);
  }
  if (target_k6.evaluated) {
    CHECK(target_k1.evaluated);
    ClassSetMetrics& s = (*set)[target_class];
    s.target_k1.Add(target_k1);
    s.target_k6.Add(target_k6);
  }
}

}  // namespace ssli::metrics
