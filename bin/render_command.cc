// ssli render: draw a scene (CSV + optional map) as SVG.
#include <algorithm>
#include <iostream>
#include <sstream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "interact/scene_labels.h"
#include "io/argoverse_csv.h"
#include "io/atomic_file.h"
#include "io/echo_text.h"
#include "io/map_catalog.h"
#include "io/output_files.h"
#include "io/scene_file.h"
#include "io/scene_svg.h"

DEFINE_double(radius, 60.0, "view radius in metres around the target");
DEFINE_string(highlight, "",
              "comma-separated TRACK_IDs drawn red; an id that is not in the scene is an error");
DEFINE_bool(
    interacting, false,
    "label the scene (SPEC §2) and draw its interacting agents red, as in the paper's figure");

namespace ssli {
namespace {

int RunRender(const std::vector<std::string>&) {
  std::string error;
  if (FLAGS_scene.empty()) {
    std::cerr << "ssli render: --scene is required\n";
    return 2;
  }
  io::MapCatalog maps;
  io::SceneFile file;
  std::string skip_reason;
  if (!maps.Open(FLAGS_map, &error) ||
      !io::LoadSceneFile(FLAGS_scene, &maps, &file, &error, &skip_reason)) {
    std::cerr << "ssli render: " << error << "\n";
    return 1;
  }
  const io::Scene& scene = file.scene;
  const io::VectorMap* map = file.map;
  io::SceneSvgOptions options;
  options.view_radius = FLAGS_radius;
  std::stringstream ids(FLAGS_highlight);
  for (std::string id; std::getline(ids, id, ',');) {
    if (id.empty()) continue;
    const bool in_scene = std::any_of(scene.tracks.begin(), scene.tracks.end(),
                                      [&id](const io::Track& t) { return t.id == id; });
    if (!in_scene) {
      std::cerr << "ssli render: --highlight: no track " << io::QuotedExcerpt(id) << " in "
                << FLAGS_scene << "\n";
      return 2;
    }
    options.highlight.insert(id);
  }
  const std::string out = FLAGS_out.empty() ? "scene.svg" : FLAGS_out;
  if (FLAGS_interacting) {
    interact::SceneLabels labels;
    interact::LabelOptions label_options;
    if (!io::ParseFrameMode(FLAGS_frame, &label_options.frame_mode) ||
        !interact::LabelScene(scene, map, label_options, &labels, &error)) {
      std::cerr << "ssli render: " << (error.empty() ? "bad --frame" : error) << "\n";
      return 1;
    }
    for (const interact::CandidateLabel& c : labels.candidates)
      if (c.kept) options.highlight.insert(scene.tracks[c.track_index].id);
    options.title = "scene " + scene.name + " (" + scene.city + "), intent " +
                    interact::IntentName(labels.intent) + ", " + std::to_string(labels.num_kept) +
                    " interacting";
  }
  io::RemoveStaleTemporaryFiles(out);
  if (!io::WriteFileAtomically(out, io::RenderSceneSvg(scene, map, options), &error)) {
    std::cerr << "ssli render: " << error << "\n";
    return 1;
  }
  std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(render, "draw a scene (lanes, past, futures) as SVG", "scene,map,out,frame",
                      ssli::RunRender);
SSLI_COMMAND_USAGE(render,
                   "ssli render --scene=FILE [--map=...] [--out=scene.svg] [--interacting]");
SSLI_COMMAND_FLAG(render, scene, "",
                  "the scene to draw: an Argoverse v1 .csv or an Argoverse 2 scenario_<id>.parquet "
                  "file (a cache record cannot be drawn: its tracks are not stored)");
SSLI_COMMAND_FLAG(render, frame, "", "target frame of --interacting's labeling: robust or paper");
