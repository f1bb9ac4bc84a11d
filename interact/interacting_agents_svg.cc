#include "interact/interacting_agents_svg.h"

#include "interact/label_classes.h"
#include "interact/scene_labels.h"

namespace ssli::interact {

bool HighlightInteractingAgents(const io::Scene& scene, const io::VectorMap* map,
                                const LabelOptions& options, io::SceneSvgOptions* svg,
                                std::string* error) {
  SceneLabels labels;
  if (!LabelScene(scene, map, options, &labels, error)) return false;
  for (const CandidateLabel& c : labels.candidates) {
    if (c.kept) svg->highlight.insert(scene.tracks[c.track_index].id);
  }
  svg->title = "scene " + scene.name + " (" + scene.city + "), intent " +
               IntentName(labels.intent) + ", " + std::to_string(labels.num_kept) + " interacting";
  return true;
}

}  // namespace ssli::interact
