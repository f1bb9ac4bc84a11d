// ssli render: draw a scene (CSV + optional map) as SVG.
#include <iostream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "interact/interacting_agents_svg.h"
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
  if (!io::AddHighlightedTracks(scene, FLAGS_highlight, &options, &error)) {
    std::cerr << "ssli render: --highlight: " << error << "\n";
    return 2;
  }
  const std::string out = FLAGS_out.empty() ? "scene.svg" : FLAGS_out;
  interact::LabelOptions label_options;
  if (FLAGS_interacting &&
      (!io::ParseFrameMode(FLAGS_frame, &label_options.frame_mode) ||
       !interact::HighlightInteractingAgents(scene, map, label_options, &options, &error))) {
    std::cerr << "ssli render: " << (error.empty() ? "bad --frame" : error) << "\n";
    return 1;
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
