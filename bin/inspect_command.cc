// ssli inspect: one scene's summary (tracks, actors, lanes, nodes, edges per
// scale), from a CSV file (+ map) or from a dataset cache.
#include <iostream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "io/dataset_cache.h"
#include "io/echo_text.h"
#include "io/map_catalog.h"
#include "io/preprocess.h"
#include "io/scene_file.h"
#include "io/scene_summary.h"

namespace ssli {
namespace {

int RunInspect(const std::vector<std::string>&) {
  std::string error;
  if (FLAGS_scene.empty()) {
    std::cerr << "ssli inspect: --scene is required\n";
    return 2;
  }
  io::PreprocessOptions preprocess;
  if (!io::ParseFrameMode(FLAGS_frame, &preprocess.frame_mode)) {
    std::cerr << "ssli inspect: --frame=" << io::QuotedExcerpt(FLAGS_frame)
              << ": must be robust or paper\n";
    return 2;
  }
  if (!FLAGS_cache.empty()) {
    if (!gflags::GetCommandLineFlagInfoOrDie("frame").is_default) {
      std::cerr << "ssli inspect: --frame applies to a scene file; a cache record keeps the "
                   "frame `ssli cache --frame` built it with\n";
      return 2;
    }
    io::DatasetCacheReader reader;
    io::CachedScene cached;
    int index = -1;
    if (!reader.Open(FLAGS_cache, &error) ||
        !io::FindCachedScene(reader, FLAGS_scene, &cached, &index, &error)) {
      std::cerr << "ssli inspect: " << error << "\n";
      return 1;
    }
    std::cout << "cache " << FLAGS_cache << " record " << index << " of " << reader.size() << "\n"
              << io::DescribeSceneTensors(cached.tensors);
    for (const auto& [tag, bytes] : cached.sections)
      std::cout << "  section " << tag << ": " << bytes.size() << " bytes\n";
    return 0;
  }
  io::MapCatalog maps;
  io::SceneFile file;
  std::string skip_reason;
  io::SceneTensors tensors;
  if (!maps.Open(FLAGS_map, &error) ||
      !io::LoadSceneFile(FLAGS_scene, &maps, &file, &error, &skip_reason)) {
    std::cerr << "ssli inspect: " << error << "\n";
    return 1;
  }
  std::cout << io::DescribeSceneFile(FLAGS_scene, file.scene, file.map);
  if (!io::PreprocessScene(file.scene, file.map, preprocess, &tensors, &error)) {
    std::cerr << "ssli inspect: " << error << "\n";
    return 1;
  }
  std::cout << io::DescribeSceneTensors(tensors);
  return 0;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(inspect, "print one scene's summary (tracks, lanes, nodes, edges)",
                      "scene,cache,map,frame", ssli::RunInspect);
SSLI_COMMAND_USAGE(inspect,
                   "ssli inspect --scene=FILE [--map=...] [--frame=robust|paper] | --cache=FILE "
                   "--scene=NAME|INDEX");
