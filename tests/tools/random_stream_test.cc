#include "tools/random_stream.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace ssli::tools {
namespace {

// Reference values from an independent Python transcription of SplitMix64
// seeding + xoshiro256** (Blackman & Vigna), checked against SplitMix64's
// published first output for state 0 (0xe220a8397b1dcdaf).
TEST(RandomStreamTest, MatchesReferenceXoshiro256StarStar) {
  RandomStream rng(42);
  EXPECT_EQ(rng.NextU64(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(rng.NextU64(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(rng.NextU64(), 0xae17533239e499a1ULL);
}

TEST(RandomStreamTest, UniformIsTheTop53Bits) {
  RandomStream a(7), b(7);
  for (int i = 0; i < 100; ++i) {
    const double u = a.Uniform();
    EXPECT_EQ(u, static_cast<double>(b.NextU64() >> 11) / 9007199254740992.0);
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(RandomStreamTest, NormalHasUnitMomentsAndIndexIsUniform) {
  RandomStream rng(123);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
  }
  // Standard errors: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032.
  EXPECT_NEAR(sum / n, 0.0, 0.012);
  EXPECT_NEAR(sum2 / n, 1.0, 0.016);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 50000; ++i) {
    const int k = rng.Index(5);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 5);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);  // 4.5 sigma
}

TEST(RandomStreamTest, MixSeedSeparatesStreams) {
  EXPECT_NE(MixSeed(1, 0), MixSeed(1, 1));
  EXPECT_NE(MixSeed(1, 0), MixSeed(0, 1));
  EXPECT_EQ(MixSeed(5, 9), MixSeed(5, 9));
  RandomStream a(MixSeed(1, 0)), b(MixSeed(1, 1));
  EXPECT_NE(a.NextU64(), b.NextU64());
}

}  // namespace
}  // namespace ssli::tools
