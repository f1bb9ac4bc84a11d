// The shared generator: SplitMix64's published first output, the reference
// xoshiro256** stream (the values of tests/tools/random_stream_test.cc, from
// an independent Python transcription) and resuming from a saved state.
#include "io/xoshiro256.h"

#include <gtest/gtest.h>

namespace ssli::io {
namespace {

TEST(Xoshiro256Test, SplitMix64MatchesItsPublishedFirstOutput) {
  uint64_t state = 0;
  EXPECT_EQ(SplitMix64(&state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(state, 0x9e3779b97f4a7c15ULL);
}

TEST(Xoshiro256Test, MatchesReferenceStreamAndResumesFromItsState) {
  Xoshiro256 rng(42);
  EXPECT_EQ(rng.Next(), 0x15780b2e0c2ec716ULL);
  const std::array<uint64_t, 4> saved = rng.state();
  EXPECT_EQ(rng.Next(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(rng.Next(), 0xae17533239e499a1ULL);
  Xoshiro256 resumed(saved);
  EXPECT_EQ(resumed.Next(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(resumed.Next(), 0xae17533239e499a1ULL);
}

}  // namespace
}  // namespace ssli::io
