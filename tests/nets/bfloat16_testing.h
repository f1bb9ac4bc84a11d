// Test helpers for the bf16 precision of the nets kernels (kernels.h).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "nets/kernels/kernels.h"

namespace ssli::nets::testing {

// Sets a GEMM precision for one test.
class ScopedGemmPrecision {
 public:
  explicit ScopedGemmPrecision(kernels::GemmPrecision p) : saved_(kernels::CurrentGemmPrecision()) {
    kernels::SetGemmPrecision(p);
  }
  ~ScopedGemmPrecision() { kernels::SetGemmPrecision(saved_); }
  ScopedGemmPrecision(const ScopedGemmPrecision&) = delete;
  ScopedGemmPrecision& operator=(const ScopedGemmPrecision&) = delete;

 private:
  kernels::GemmPrecision saved_;
};

// x rounded to bfloat16 (8 significant bits), to nearest with ties to even:
// frexp puts x in [0.5, 1) * 2^e, so 8 bits are the integer part of x * 2^8,
// and nearbyint rounds ties to even in the default rounding mode.
inline float RoundedToBfloat16(float x) {
  int exponent;
  const double mantissa = std::frexp(static_cast<double>(x), &exponent);
  return static_cast<float>(std::ldexp(std::nearbyint(std::ldexp(mantissa, 8)), exponent - 8));
}

// `size` floats uniform in [-1, 1) from `seed`.
inline std::vector<float> RandomFloats(int64_t size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(-1, 1);
  std::vector<float> v(size);
  for (float& x : v) x = uniform(rng);
  return v;
}

template <typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(T) * a.size()) == 0;
}

}  // namespace ssli::nets::testing
