// The seeded RNG of the training loop's per-epoch shuffles: xoshiro256**
// (io/xoshiro256.h) with its whole state exposed so checkpoints can save
// and restore it, and a Fisher-Yates shuffle with an unbiased bounded draw. Unlike std::shuffle /
// std::uniform_int_distribution, whose algorithms are up to the standard library, the sequence is
// fixed by this file, so a seed gives the same epochs on every platform.
//
//   ShuffleRng rng(/*seed=*/1);
//   std::vector<int64_t> order = rng.Permutation(num_samples);
//   std::array<uint64_t, 4> saved = rng.state();
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "io/xoshiro256.h"

namespace ssli::solver {

class ShuffleRng {
 public:
  explicit ShuffleRng(uint64_t seed) : bits_(seed) {}
  explicit ShuffleRng(const std::array<uint64_t, 4>& state) : bits_(state) {}

  uint64_t Next() { return bits_.Next(); }
  // Uniform in [0, bound), bound >= 1 (Lemire's multiply-and-reject).
  uint64_t Below(uint64_t bound);
  // A uniformly random permutation of 0..n-1.
  std::vector<int64_t> Permutation(int64_t n);

  const std::array<uint64_t, 4>& state() const { return bits_.state(); }

 private:
  io::Xoshiro256 bits_;
};

}  // namespace ssli::solver
