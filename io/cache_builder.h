// Builds a dataset cache from Argoverse-format CSV scenes, in parallel, in
// input order (deterministic), with bounded memory: at most a few scenes per
// worker are in flight whatever the dataset size. A bad scene is skipped and
// counted by reason, with its message kept; it never stops the build.
//
//   ssli::io::CacheBuildOptions options;
//   options.inputs = ssli::io::ListSceneFiles("data/train", &error);
//   options.output_path = "train.cache";
//   options.map = "data/maps";  options.jobs = 2;
//   ssli::io::CacheBuildSummary summary;
//   if (!ssli::io::BuildDatasetCache(options, &summary, &error)) LOG(FATAL) << error;
//   std::cout << summary.Table();
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/dataset_cache.h"
#include "io/preprocess.h"
#include "io/scene.h"
#include "io/vector_map.h"

namespace ssli::io {

// Extra per-scene work (e.g. interaction labelling) run by the workers after
// preprocessing. Return false to skip the scene: set *skip_reason (a
// snake_case key) and *error (left empty for a deliberate skip, e.g. a
// selection: counted under its reason, no message kept). Must be thread-safe.
using SceneProcessor =
    std::function<bool(const Scene& scene, const VectorMap* map, CachedScene* cached,
                       std::string* skip_reason, std::string* error)>;

struct CacheBuildOptions {
  std::vector<std::string> inputs;  // CSV paths, processed and written in this order
  std::string output_path;
  std::string map;  // file or directory (MapCatalog); "" = map-free
  PreprocessOptions preprocess;
  int jobs = 2;                      // worker threads
  SceneProcessor processor;          // optional
  std::string metadata_json = "{}";  // stored in the cache header
  bool show_progress = true;         // progress line on stderr
  std::string progress_label = "cache";
  int max_error_messages = 20;  // kept in the summary

  bool IsValid(std::string* error) const;
};

struct CacheBuildSummary {
  int scenes_read = 0;  // input files attempted
  int scenes_written = 0;
  std::map<std::string, int> skipped;  // reason -> count
  std::vector<std::string> errors;     // first messages, "<file>:<line>: ..."
  double seconds = 0;
  // Dataset facts over written scenes.
  long long actors = 0, lane_nodes = 0, edges = 0;
  int map_free_scenes = 0;
  int observation_only_scenes = 0;                 // test-split scenes: no future (io/scene.h)
  std::map<std::string, long long> actor_classes;  // AgentClassName -> count

  int scenes_skipped() const;
  std::string Table() const;  // human-readable summary
  std::string Json() const;   // same figures as JSON
};

// *.csv files of a directory and Argoverse 2 scenario_<id>.parquet files in
// it or in its subdirectories (one folder per scenario), sorted by path; or
// the file itself.
std::vector<std::string> ListSceneFiles(const std::string& file_or_dir, std::string* error);

// False (with *summary filled) if the output cannot be written or if every
// input was skipped: then nothing is written and an existing output_path is
// left as it was.
bool BuildDatasetCache(const CacheBuildOptions& options, CacheBuildSummary* summary,
                       std::string* error);

}  // namespace ssli::io
