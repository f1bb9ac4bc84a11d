#include "io/cache_merge.h"

#include "io/dataset_cache.h"

namespace ssli::io {

bool MergeDatasetCaches(const std::vector<std::string>& parts, const std::string& output,
                        int64_t* records, std::string* error) {
  *records = 0;
  if (parts.empty()) {
    *error = "no caches to merge";
    return false;
  }
  std::vector<DatasetCacheReader> readers(parts.size());
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!readers[i].Open(parts[i], error)) return false;
    if (readers[i].metadata() != readers[0].metadata()) {
      *error = parts[i] + ": metadata " + readers[i].metadata() + " differs from " + parts[0] +
               "'s " + readers[0].metadata() + " (parts of different runs?)";
      return false;
    }
  }
  DatasetCacheWriter writer;
  if (!writer.Open(output, readers[0].metadata(), error)) return false;
  CachedScene scene;
  for (const DatasetCacheReader& reader : readers) {
    for (int r = 0; r < reader.size(); ++r) {
      scene.sections.clear();
      if (!reader.Read(r, &scene, error) || !writer.Append(scene, error)) return false;
      ++*records;
    }
  }
  return writer.Finish(error);
}

std::vector<std::string> ShardOfFiles(const std::vector<std::string>& files, int shard,
                                      int num_shards) {
  const size_t n = files.size();
  const size_t first = n * shard / num_shards, last = n * (shard + 1) / num_shards;
  return std::vector<std::string>(files.begin() + first, files.begin() + last);
}

}  // namespace ssli::io
