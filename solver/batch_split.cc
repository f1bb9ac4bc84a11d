#include "solver/batch_split.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

namespace ssli::solver {

std::vector<int> SplitByCost(std::span<const double> costs, int parts) {
  CHECK_GE(parts, 1);
  const int n = static_cast<int>(costs.size());
  std::vector<double> cumulative(n + 1, 0.0);
  for (int i = 0; i < n; ++i) cumulative[i + 1] = cumulative[i] + costs[i];
  const int filled = std::max(1, std::min(parts, n));
  std::vector<int> bounds = {0};
  for (int k = 1; k < filled; ++k) {
    const double target = cumulative[n] * k / filled;
    int best = bounds.back() + 1;
    for (int b = best; b <= n - (filled - k); ++b) {
      if (std::abs(cumulative[b] - target) < std::abs(cumulative[best] - target)) best = b;
    }
    bounds.push_back(best);
  }
  bounds.resize(parts + 1, n);
  return bounds;
}

std::vector<int> SplitBatch(const io::DatasetCacheReader& cache, std::span<const int64_t> samples,
                            int parts) {
  std::vector<double> costs;
  costs.reserve(samples.size());
  for (int64_t s : samples)
    costs.push_back(static_cast<double>(cache.record_bytes(static_cast<int>(s))));
  return SplitByCost(costs, parts);
}

void RankRange(int64_t size, int rank, int ranks, int64_t* first, int64_t* last) {
  CHECK(ranks >= 1 && rank >= 0 && rank < ranks);
  *first = size * rank / ranks;
  *last = size * (rank + 1) / ranks;
}

}  // namespace ssli::solver
