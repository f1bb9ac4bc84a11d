// How a training or validation batch is divided between shards (the ranks
// of a data-parallel job, and the tapes inside each rank): into `parts`
// contiguous runs of the batch's sample list, of about equal work, decided
// from the cache's offset table alone (record sizes grow with a scene's
// actors and lane nodes, and so does its cost), so every rank computes the
// same split without reading any scene but its own.
//
// Boundary k is placed where the cumulative record bytes come closest to
// k / parts of the total, keeping at least one scene per part while there
// are scenes enough; a batch with fewer scenes than parts leaves the last
// parts empty. The split depends on the samples and `parts` only, which is
// what lets an N-rank job reproduce a one-process run with N shards.
//
//   std::vector<int> bounds = SplitBatch(cache, batch, /*parts=*/4);
//   // part p is batch[bounds[p], bounds[p + 1])
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "io/dataset_cache.h"

namespace ssli::solver {

// parts + 1 ascending boundaries into `samples` (bounds[0] = 0,
// bounds[parts] = samples.size()). `parts` >= 1.
std::vector<int> SplitBatch(const io::DatasetCacheReader& cache, std::span<const int64_t> samples,
                            int parts);

// The same rule on explicit per-sample costs.
std::vector<int> SplitByCost(std::span<const double> costs, int parts);

// Records [first, last) of a cache of `size` records owned by rank `rank`
// of `ranks` for a whole-cache pass (a scan, validation, evaluation):
// contiguous, sizes differing by at most one.
void RankRange(int64_t size, int rank, int ranks, int64_t* first, int64_t* last);

}  // namespace ssli::solver
