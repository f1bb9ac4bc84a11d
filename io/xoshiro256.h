// The one pseudo-random generator of the project: xoshiro256** (Blackman &
// Vigna), its 256-bit state seeded through SplitMix64. Its sequence is fixed
// by this file, unlike the engines and distributions of the standard library
// whose algorithms are implementation-defined, so a seed gives the same
// numbers on every platform. The bounded draws built on it live with their
// users (solver/shuffle_rng.h: training shuffles; tools/random_stream.h:
// scene generation), whose sequences must not change.
//
//   Xoshiro256 rng(/*seed=*/1);
//   uint64_t bits = rng.Next();
//   std::array<uint64_t, 4> saved = rng.state();  // restart with Xoshiro256(saved)
#pragma once

#include <array>
#include <cstdint>

namespace ssli::io {

// One step of SplitMix64: advances *state and returns a well-mixed word.
uint64_t SplitMix64(uint64_t* state);

class Xoshiro256 {
 public:
  // The four state words are the first four SplitMix64 outputs from `seed`.
  explicit Xoshiro256(uint64_t seed);
  explicit Xoshiro256(const std::array<uint64_t, 4>& state) : s_(state) {}

  uint64_t Next();
  const std::array<uint64_t, 4>& state() const { return s_; }

 private:
  std::array<uint64_t, 4> s_;
};

}  // namespace ssli::io
