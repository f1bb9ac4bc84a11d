// A scene picture with its interacting agents marked (`ssli render
// --interacting`): the agents the labeling keeps (docs/design.md §2) are
// highlighted and the title names the scene's intent and their count.
//
//   ssli::io::SceneSvgOptions svg;
//   if (!ssli::interact::HighlightInteractingAgents(scene, map, {}, &svg, &error)) ...
//   std::string picture = ssli::io::RenderSceneSvg(scene, map, svg);
#pragma once

#include <string>

#include "interact/label_options.h"
#include "io/scene.h"
#include "io/scene_svg.h"
#include "io/vector_map.h"

namespace ssli::interact {

// Labels the scene (LabelScene) and adds the kept candidates' track ids to
// svg->highlight; sets svg->title. False with the labeling's error.
bool HighlightInteractingAgents(const io::Scene& scene, const io::VectorMap* map,
                                const LabelOptions& options, io::SceneSvgOptions* svg,
                                std::string* error);

}  // namespace ssli::interact
