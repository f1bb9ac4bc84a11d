// ssli inspect: one scene's summary (tracks, actors, lanes, nodes, edges per
// scale), from a CSV file (+ map) or from a dataset cache.
#include <cstdio>
#include <iostream>
#include <set>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "io/argoverse_csv.h"
#include "io/dataset_cache.h"
#include "io/echo_text.h"
#include "io/map_catalog.h"
#include "io/preprocess.h"
#include "io/scene_file.h"

namespace ssli {
namespace {

void PrintTensors(const io::SceneTensors& t) {
  std::set<int64_t> lanes(t.graph.lane_id.begin(), t.graph.lane_id.end());
  std::printf("scene %s  city %s\n", t.name.c_str(), t.city.c_str());
  std::printf("  frame origin (%.3f, %.3f)  heading %.2f deg\n", t.frame.origin.x(),
              t.frame.origin.y(), t.frame.heading * 180.0 / M_PI);
  int full_future = 0;
  for (int a = 0; a < t.num_actors(); ++a) full_future += t.future_valid.row(a).sum() == 30;
  std::printf("  actors %d (with all 30 future steps: %d)  target %s\n", t.num_actors(),
              full_future, t.track_id.empty() ? "-" : t.track_id[0].c_str());
  std::printf("  lanes %zu  lane nodes %d  left edges %d  right edges %d\n", lanes.size(),
              t.graph.num_nodes(), t.graph.left.size(), t.graph.right.size());
  std::printf("  %-8s %10s %10s\n", "hops", "pre", "suc");
  for (int d = 0; d < io::kNumDilations; ++d)
    std::printf("  %-8d %10d %10d\n", io::kDilationHops[d], t.graph.pre[d].size(),
                t.graph.suc[d].size());
}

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
    if (!reader.Open(FLAGS_cache, &error)) {
      std::cerr << "ssli inspect: " << error << "\n";
      return 1;
    }
    for (int i = 0; i < reader.size(); ++i) {
      io::CachedScene s;
      if (!reader.Read(i, &s, &error)) {
        std::cerr << "ssli inspect: " << error << "\n";
        return 1;
      }
      if (s.tensors.name == FLAGS_scene || std::to_string(i) == FLAGS_scene) {
        std::printf("cache %s record %d of %d\n", FLAGS_cache.c_str(), i, reader.size());
        PrintTensors(s.tensors);
        for (const auto& [tag, bytes] : s.sections)
          std::printf("  section %u: %zu bytes\n", tag, bytes.size());
        return 0;
      }
    }
    std::cerr << "ssli inspect: no scene " << io::QuotedExcerpt(FLAGS_scene) << " in "
              << FLAGS_cache << "\n";
    return 1;
  }
  io::MapCatalog maps;
  io::SceneFile file;
  std::string skip_reason;
  if (!maps.Open(FLAGS_map, &error) ||
      !io::LoadSceneFile(FLAGS_scene, &maps, &file, &error, &skip_reason)) {
    std::cerr << "ssli inspect: " << error << "\n";
    return 1;
  }
  const io::Scene& scene = file.scene;
  const io::VectorMap* map = file.map;
  int observed_now = 0;
  for (const io::Track& t : scene.tracks) observed_now += t.valid[io::kNowStep];
  std::printf("file %s: %zu tracks (%d observed at step 19), %.3f s span%s\n", FLAGS_scene.c_str(),
              scene.tracks.size(), observed_now,
              scene.timestamps[scene.num_steps() - 1] - scene.timestamps[0],
              scene.observation_only ? ", observation-only (no future)" : "");
  if (map != nullptr) std::printf("map: %d lanes\n", map->NumLanes());
  io::SceneTensors t;
  if (!io::PreprocessScene(scene, map, preprocess, &t, &error)) {
    std::cerr << "ssli inspect: " << error << "\n";
    return 1;
  }
  PrintTensors(t);
  return 0;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(inspect, "print one scene's summary (tracks, lanes, nodes, edges)",
                      "scene,cache,map,frame", ssli::RunInspect);
SSLI_COMMAND_USAGE(inspect,
                   "ssli inspect --scene=FILE [--map=...] [--frame=robust|paper] | --cache=FILE "
                   "--scene=NAME|INDEX");
