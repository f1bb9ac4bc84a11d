#include "solver/cache_scan.h"

#include <vector>

#include "solver/labeled_batch.h"

namespace ssli::solver {
namespace {

// The name of the first tensor of `scene` holding a non-finite value, or null.
const char* NonFiniteTensor(const SceneTensors& scene) {
  const std::pair<const char*, const MatrixXfR*> tensors[] = {{"past", &scene.past},
                                                              {"ctrs", &scene.ctrs},
                                                              {"future", &scene.future},
                                                              {"future_valid", &scene.future_valid},
                                                              {"lane ctrs", &scene.graph.ctrs},
                                                              {"lane feats", &scene.graph.feats}};
  for (const auto& [name, m] : tensors) {
    if (!m->allFinite()) return name;
  }
  return nullptr;
}

}  // namespace

std::string CacheScan::ToString() const {
  std::string s = std::to_string(scenes) + " scenes (" + std::to_string(scenes - map_free_scenes) +
                  " with a map), " + std::to_string(actors) + " actors (" +
                  std::to_string(actors_with_future) + " with a future)";
  if (interactive_scenes > 0 || interacting_pairs > 0) {
    s += ", " + std::to_string(interactive_scenes) + " interactive, " +
         std::to_string(interacting_pairs) + " interacting pairs";
  }
  return s;
}

bool ScanCache(const DatasetCacheReader& cache, bool need_labels, CacheScan* scan,
               std::string* error) {
  *scan = CacheScan();
  if (!cache.ContentDigest(&scan->content_digest, error)) return false;
  LabeledBatch batch;
  for (int64_t record = 0; record < cache.size(); ++record) {
    const int64_t one[1] = {record};
    if (!batch.Read(cache, one, need_labels, error)) return false;
    const SceneTensors& scene = batch.scene(0);
    if (const char* tensor = NonFiniteTensor(scene)) {
      *error = cache.path() + ": record " + std::to_string(record) + " ('" + scene.name +
               "'): non-finite value in its " + tensor + " tensor";
      return false;
    }
    ++scan->scenes;
    scan->actors += scene.num_actors();
    for (int a = 0; a < scene.num_actors(); ++a) {
      bool has_future = false;
      for (int t = 0; t < scene.future_valid.cols(); ++t)
        has_future |= scene.future_valid(a, t) > 0.5f;
      scan->actors_with_future += has_future;
      if (a == 0) scan->targets_with_future += has_future;
    }
    scan->lane_nodes += scene.graph.num_nodes();
    scan->map_free_scenes += scene.graph.num_nodes() == 0;
    scan->interactive_scenes += !batch.pairs().empty();
    scan->interacting_pairs += static_cast<int64_t>(batch.pairs().size());
  }
  return true;
}

}  // namespace ssli::solver
