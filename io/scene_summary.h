// The text `ssli inspect` prints for one scene: the raw file's tracks and
// time span, and the preprocessed tensors' frame, actors, lanes and edges
// per dilation (docs/design.md §1); and the lookup of a cache record by
// scene name or index.
//
//   std::cout << ssli::io::DescribeSceneFile("2645.csv", scene, map)
//             << ssli::io::DescribeSceneTensors(tensors);
//   ssli::io::CachedScene cached;
//   int index;
//   if (!ssli::io::FindCachedScene(reader, "2645", &cached, &index, &error)) ...
#pragma once

#include <string>

#include "io/dataset_cache.h"
#include "io/preprocess.h"
#include "io/scene.h"
#include "io/vector_map.h"

namespace ssli::io {

// "file <path>: N tracks (M observed at step 19), S s span[, observation-only]"
// and, with a map, its lane count.
std::string DescribeSceneFile(const std::string& path, const Scene& scene, const VectorMap* map);

// Name, city, frame, actors (with a full future), target, lanes, lane nodes,
// lateral edges, and the predecessor/successor edges of every dilation.
std::string DescribeSceneTensors(const SceneTensors& tensors);

// The record whose scene name is `name_or_index`, else the record with that
// decimal index. False with "no scene NAME in PATH" (or a read error)
// otherwise.
bool FindCachedScene(const DatasetCacheReader& reader, const std::string& name_or_index,
                     CachedScene* scene, int* index, std::string* error);

}  // namespace ssli::io
