#include "solver/shuffle_rng.h"

#include <utility>

#include <glog/logging.h>

namespace ssli::solver {

uint64_t ShuffleRng::Below(uint64_t bound) {
  CHECK_GE(bound, 1u);
  unsigned __int128 m = static_cast<unsigned __int128>(Next()) * bound;
  uint64_t low = static_cast<uint64_t>(m);
  if (low < bound) {
    const uint64_t threshold = -bound % bound;
    while (low < threshold) {
      m = static_cast<unsigned __int128>(Next()) * bound;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

std::vector<int64_t> ShuffleRng::Permutation(int64_t n) {
  CHECK_GE(n, 0);
  std::vector<int64_t> order(n);
  for (int64_t i = 0; i < n; ++i) order[i] = i;
  for (int64_t i = n - 1; i > 0; --i) {
    std::swap(order[i], order[Below(static_cast<uint64_t>(i) + 1)]);
  }
  return order;
}

}  // namespace ssli::solver
