// RoundToBfloat16 of isa_kernels.h: the operand rounding of bf16 products
// (gemm.cc), one copy per instruction set. Plain integer code that the
// compiler vectorises (the rounding is memory-bound, so AVX512_BF16's
// conversion instruction would not change its speed).
#include <cstdint>
#include <cstring>

#include "nets/kernels/isa_kernels.h"
#include "nets/kernels/partial_sums.h"

namespace ssli::nets::kernels::SSLI_KERNEL_ISA {
namespace {

// The upper 16 bits of x rounded to nearest, ties to even; a NaN keeps a
// set mantissa bit (quiet), so it never rounds to infinity.
inline uint16_t Bfloat16Bits(float x) {
  uint32_t u;
  std::memcpy(&u, &x, sizeof(u));
  const bool nan = (u & 0x7fffffffu) > 0x7f800000u;
  const uint32_t rounded = (u + 0x7fffu + ((u >> 16) & 1u)) >> 16;
  return static_cast<uint16_t>(nan ? (u >> 16) | 0x40u : rounded);
}

}  // namespace

void RoundToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t ld, uint16_t* dst) {
#pragma omp parallel for schedule(static) if (internal::Parallel(rows * cols))
  for (int64_t r = 0; r < rows; ++r) {
    const float* s = src + r * ld;
    uint16_t* d = dst + r * cols;
#pragma omp simd
    for (int64_t c = 0; c < cols; ++c) d[c] = Bfloat16Bits(s[c]);
  }
}

}  // namespace ssli::nets::kernels::SSLI_KERNEL_ISA
