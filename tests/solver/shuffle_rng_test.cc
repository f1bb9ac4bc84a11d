#include "solver/shuffle_rng.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

namespace ssli::solver {
namespace {

// Reference values from an independent Python implementation of splitmix64
// and xoshiro256** (Blackman & Vigna).
TEST(ShuffleRngTest, MatchesReferenceSequence) {
  ShuffleRng rng(1);
  const std::array<uint64_t, 4> seeded = {0x910a2dec89025cc1ULL, 0xbeeb8da1658eec67ULL,
                                          0xf893a2eefb32555eULL, 0x71c18690ee42c90bULL};
  EXPECT_EQ(rng.state(), seeded);
  EXPECT_EQ(rng.Next(), 0xb3f2af6d0fc710c5ULL);
  EXPECT_EQ(rng.Next(), 0x853b559647364ceaULL);
  EXPECT_EQ(rng.Next(), 0x92f89756082a4514ULL);
}

TEST(ShuffleRngTest, PermutationMatchesReferenceAndResumesFromState) {
  ShuffleRng rng(1);
  EXPECT_EQ(rng.Permutation(10), (std::vector<int64_t>{3, 6, 1, 5, 0, 9, 2, 8, 4, 7}));
  const std::array<uint64_t, 4> saved = rng.state();
  const std::vector<int64_t> next = rng.Permutation(1000);
  ShuffleRng restored(saved);
  EXPECT_EQ(restored.Permutation(1000), next);
  std::vector<int64_t> sorted = next;
  std::sort(sorted.begin(), sorted.end());
  for (int64_t i = 0; i < 1000; ++i) EXPECT_EQ(sorted[i], i);
}

TEST(ShuffleRngTest, BelowIsInRangeAndRoughlyUniform) {
  ShuffleRng rng(7);
  std::vector<int> counts(6, 0);
  for (int i = 0; i < 60000; ++i) {
    const uint64_t v = rng.Below(6);
    ASSERT_LT(v, 6u);
    ++counts[v];
  }
  // Binomial(60000, 1/6): sd ~ 91; 5 sd is 456.
  for (int c : counts) EXPECT_NEAR(c, 10000, 456);
  EXPECT_EQ(rng.Below(1), 0u);
}

}  // namespace
}  // namespace ssli::solver
