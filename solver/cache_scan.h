// A full read of a training or validation cache before a run starts: every
// record's checksum and decoding (and, for pretext training, its
// interaction labels) is verified and its tensors must be finite, so a
// corrupted, unlabeled or NaN-holding cache is reported up front -- before
// anything in the run directory is written -- rather than hours into
// training. Also counts what the set holds.
//
//   CacheScan scan;
//   if (!ScanCache(reader, /*need_labels=*/true, &scan, &error)) return false;
//   LOG(INFO) << scan.ToString();
#pragma once

#include <cstdint>
#include <string>

#include "io/dataset_cache.h"
#include "solver/rank_group.h"

namespace ssli::solver {

struct CacheScan {
  int scenes = 0;
  int64_t actors = 0;
  int64_t actors_with_future = 0;  // actors with a valid future step: the main loss's
  int targets_with_future = 0;     // targets with a valid future step: validation's
  int64_t lane_nodes = 0;
  int map_free_scenes = 0;
  int interactive_scenes = 0;     // with labels: k_T >= 1 (SPEC §2)
  int64_t interacting_pairs = 0;  // with labels: sum of k_T
  uint32_t content_digest = 0;    // DatasetCacheReader::ContentDigest

  // "5 scenes (0 with a map), 73 actors (70 with a future), 4 interactive, 7 pairs".
  std::string ToString() const;
};

// False with "<cache>: record <i>: <problem>" at the first bad record.
bool ScanCache(const io::DatasetCacheReader& cache, bool need_labels, CacheScan* scan,
               std::string* error);
// ScanCache of records [first, last) only.
bool ScanRecords(const io::DatasetCacheReader& cache, bool need_labels, int64_t first, int64_t last,
                 CacheScan* scan, std::string* error);
// ScanCache of the job: each rank reads only its RankRange of the records
// (batch_split.h) and the counts are summed; a bad record on any rank
// fails every rank with that rank's message.
bool ScanCacheOnRanks(const io::DatasetCacheReader& cache, bool need_labels, RankGroup& ranks,
                      CacheScan* scan, std::string* error);

}  // namespace ssli::solver
