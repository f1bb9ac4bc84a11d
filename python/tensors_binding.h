// The bound objects python/model_binding.cc shares with
// python/tensors_binding.cc.
#pragma once

#include <memory>
#include <mutex>

#include "io/dataset_cache.h"
#include "metrics/eval_cache_forecast.h"
#include "python/binding.h"

namespace ssli::python {

// ssli.SceneTensors: one scene's tensors (and, from a cache, its sections).
// Immutable once made; `truth` is decoded on first use.
struct CachedSceneObject {
  io::CachedScene scene;
  mutable std::mutex truth_mutex;
  mutable std::unique_ptr<metrics::CachedSceneTruth> truth;
};

// The reader inside an ssli.CacheReader object.
const io::DatasetCacheReader& CacheReaderOf(py::handle reader);

}  // namespace ssli::python
