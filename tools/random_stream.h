// A small, portable pseudo-random stream for data generation.
//
// std::uniform_real_distribution and std::normal_distribution are
// implementation-defined, so the same seed could give different scenes with
// another standard library. RandomStream (xoshiro256**, io/xoshiro256.h)
// defines every draw itself: the same seed gives the same numbers
// everywhere, which is what "deterministic by seed" needs.
//
//   ssli::tools::RandomStream rng(ssli::tools::MixSeed(seed, scene_index));
//   double u = rng.Uniform();        // [0, 1)
//   double n = rng.Normal();         // N(0, 1)
//   int k = rng.Index(10);           // 0..9
#pragma once

#include <cstdint>

#include "io/xoshiro256.h"

namespace ssli::tools {

// Combines two values into a well-spread 64-bit seed (SplitMix64 of a^b'),
// so streams for (seed, 0), (seed, 1), ... are unrelated.
uint64_t MixSeed(uint64_t a, uint64_t b);

class RandomStream {
 public:
  explicit RandomStream(uint64_t seed) : bits_(seed) {}

  uint64_t NextU64() { return bits_.Next(); }
  // Uniform on [0, 1) with 53 random bits.
  double Uniform();
  // Standard normal (Box-Muller; one draw per call, the pair's second value
  // is kept for the next call).
  double Normal();
  // Uniform integer in [0, n); CHECK-fails unless n > 0. Rejection sampling,
  // so there is no modulo bias.
  int Index(int n);

 private:
  io::Xoshiro256 bits_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace ssli::tools
