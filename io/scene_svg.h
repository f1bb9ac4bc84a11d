// Draws a scene as SVG: lanes (grey, with direction ticks; intersection
// lanes dashed), every actor's past (black), the target's future (yellow),
// other futures (grey, or red for highlighted tracks such as the interacting
// agents), current positions as dots, optional predicted modes (blue, opacity
// by probability) and marked steps (rings or squares in a given colour, e.g.
// the two kinds of CAM event). The view is centred on the target at step 19,
// north up, with a scale bar; the legend lists only what is drawn.
//
//   ssli::io::SceneSvgOptions options;
//   options.highlight = {"track-7"};
//   std::string svg = ssli::io::RenderSceneSvg(scene, &map, options);
#pragma once

#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/scene.h"
#include "io/vector_map.h"

namespace ssli::io {

struct PredictedMode {
  std::string track_id;
  double probability = 1.0;
  std::vector<Eigen::Vector2d> xy;  // city coordinates, future steps 1..30
};

enum class MarkShape { kRing, kSquare };

struct MarkedPoint {
  Eigen::Vector2d xy;  // city coordinates
  std::string label;   // tooltip
  MarkShape shape = MarkShape::kRing;
  std::string colour = "#e00000";
  std::string legend = "marked step";  // the legend entry of this kind of mark
};

struct SceneSvgOptions {
  double view_radius = 60.0;  // metres around the target at step 19
  double pixels_per_metre = 6.0;
  std::set<std::string> highlight;  // track ids drawn red (interacting agents)
  std::string highlight_legend = "interacting: red";
  std::vector<PredictedMode> predictions;
  std::vector<MarkedPoint> marks;
  std::string title;  // default: scene name and city
};

std::string RenderSceneSvg(const Scene& scene, const VectorMap* map,
                           const SceneSvgOptions& options);

}  // namespace ssli::io
