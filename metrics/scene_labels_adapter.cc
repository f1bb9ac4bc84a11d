#include "metrics/scene_labels_adapter.h"

#include <unordered_map>

#include <glog/logging.h>

namespace ssli::metrics {

bool AttachSceneLabels(const io::Scene& scene, const interact::SceneLabels& labels,
                       SceneForecast* forecast, std::string* error) {
  CHECK(forecast != nullptr);
  auto fail = [&](const std::string& problem) {
    if (error) *error = scene.name + ": " + problem;
    return false;
  };
  const int num_tracks = static_cast<int>(scene.tracks.size());
  if (labels.target_index != scene.target_index || labels.target_index < 0 ||
      labels.target_index >= num_tracks)
    return fail("labels are for track index " + std::to_string(labels.target_index) +
                ", the scene's target is " + std::to_string(scene.target_index));
  std::unordered_map<std::string, int> agent_of;
  for (int i = 0; i < static_cast<int>(forecast->agents.size()); ++i)
    agent_of[forecast->agents[i].track_id] = i;
  const std::string& target_id = scene.tracks[labels.target_index].id;
  if (forecast->target < 0 || forecast->target >= static_cast<int>(forecast->agents.size()) ||
      forecast->agents[forecast->target].track_id != target_id)
    return fail("the forecast's target is not the labeled target '" + target_id + "'");

  std::vector<int> interacting;
  std::vector<bool> weak;
  for (const interact::CandidateLabel& c : labels.candidates) {
    if (!c.kept) continue;
    if (c.track_index < 0 || c.track_index >= num_tracks)
      return fail("candidate track index " + std::to_string(c.track_index) + " out of range");
    const std::string& id = scene.tracks[c.track_index].id;
    auto it = agent_of.find(id);
    if (it == agent_of.end()) return fail("interacting track '" + id + "' has no prediction");
    interacting.push_back(it->second);
    weak.push_back(
        !c.labels[interact::PretextTask::kTypeOfInteraction].valid ||
        c.labels[interact::PretextTask::kTypeOfInteraction].As<interact::Interaction>() ==
            interact::Interaction::kWeak);
  }
  forecast->labels_available = true;
  forecast->interactive = !interacting.empty();
  forecast->interacting = std::move(interacting);
  forecast->interacting_weak = std::move(weak);
  return true;
}

}  // namespace ssli::metrics
