#include "solver/cache_scan.h"

#include <vector>

#include "solver/batch_split.h"
#include "solver/labeled_batch.h"

namespace ssli::solver {
namespace {

// The name of the first tensor of `scene` holding a non-finite value, or null.
const char* NonFiniteTensor(const io::SceneTensors& scene) {
  const std::pair<const char*, const io::MatrixXfR*> tensors[] = {
      {"past", &scene.past},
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

bool ScanCache(const io::DatasetCacheReader& cache, bool need_labels, CacheScan* scan,
               std::string* error) {
  return ScanRecords(cache, need_labels, 0, cache.size(), scan, error);
}

bool ScanCacheOnRanks(const io::DatasetCacheReader& cache, bool need_labels, RankGroup& ranks,
                      CacheScan* scan, std::string* error) {
  if (ranks.size() == 1) return ScanCache(cache, need_labels, scan, error);
  int64_t first, last;
  RankRange(cache.size(), ranks.rank(), ranks.size(), &first, &last);
  const bool ok = ScanRecords(cache, need_labels, first, last, scan, error);
  if (!ranks.ExchangeStatus(ok, error)) return false;
  const std::vector<double> mine = {static_cast<double>(scan->scenes),
                                    static_cast<double>(scan->actors),
                                    static_cast<double>(scan->actors_with_future),
                                    static_cast<double>(scan->targets_with_future),
                                    static_cast<double>(scan->lane_nodes),
                                    static_cast<double>(scan->map_free_scenes),
                                    static_cast<double>(scan->interactive_scenes),
                                    static_cast<double>(scan->interacting_pairs)};
  std::vector<double> all;
  std::vector<int64_t> offsets;
  if (!ranks.AllGather(mine, &all, &offsets, error)) return false;
  std::vector<double> sum(mine.size(), 0.0);
  for (size_t i = 0; i < all.size(); ++i) sum[i % mine.size()] += all[i];
  scan->scenes = static_cast<int>(sum[0]);
  scan->actors = static_cast<int64_t>(sum[1]);
  scan->actors_with_future = static_cast<int64_t>(sum[2]);
  scan->targets_with_future = static_cast<int>(sum[3]);
  scan->lane_nodes = static_cast<int64_t>(sum[4]);
  scan->map_free_scenes = static_cast<int>(sum[5]);
  scan->interactive_scenes = static_cast<int>(sum[6]);
  scan->interacting_pairs = static_cast<int64_t>(sum[7]);
  return true;
}

bool ScanRecords(const io::DatasetCacheReader& cache, bool need_labels, int64_t first, int64_t last,
                 CacheScan* scan, std::string* error) {
  *scan = CacheScan();
  if (!cache.ContentDigest(&scan->content_digest, error)) return false;
  LabeledBatch batch;
  for (int64_t record = first; record < last; ++record) {
    const int64_t one[1] = {record};
    if (!batch.Read(cache, one, need_labels, error)) return false;
    const io::SceneTensors& scene = batch.scene(0);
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
