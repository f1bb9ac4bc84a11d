// One row of floats rounded to bfloat16 bits (Bfloat16Bits of
// bfloat16_bits.h for every value), for the rounding kernels (bfloat16.cc,
// sequence.cc). Internal to the ISA kernels.
//
// In the x86-64-v4 library, on a CPU with AVX512_BF16, whole vectors of 16
// go through VCVTNEPS2BF16, which rounds to nearest even and quiets a NaN
// exactly as Bfloat16Bits does, but treats a denormal input as zero: a
// vector holding a denormal takes Bfloat16Bits instead, so every value gets
// Bfloat16Bits's bits (tests/nets/gemm_test.cc checks denormals, NaNs,
// infinities and ties against the definition). The integer formula needs
// ~10 vector instructions per 16 values; the conversion is one.
#pragma once

#include <immintrin.h>

#include <cstdint>

#include "nets/kernels/bfloat16_bits.h"

namespace ssli::nets::kernels::internal {

inline void RoundRowPortable(int64_t cols, const float* s, uint16_t* d) {
#pragma omp simd
  for (int64_t c = 0; c < cols; ++c) d[c] = Bfloat16Bits(s[c]);
}

#if defined(__AVX512F__)
__attribute__((target("avx512bf16"))) inline void RoundRowNative(int64_t cols, const float* s,
                                                                 uint16_t* d) {
  const __m512i exponent = _mm512_set1_epi32(0x7f800000);
  const __m512i mantissa = _mm512_set1_epi32(0x007fffff);
  int64_t c = 0;
  for (; c + 16 <= cols; c += 16) {
    const __m512 x = _mm512_loadu_ps(s + c);
    const __m512i bits = _mm512_castps_si512(x);
    const __mmask16 denormal =
        _mm512_mask_test_epi32_mask(_mm512_testn_epi32_mask(bits, exponent), bits, mantissa);
    if (denormal) {
      RoundRowPortable(16, s + c, d + c);
      continue;
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(d + c), (__m256i)_mm512_cvtneps_pbh(x));
  }
  RoundRowPortable(cols - c, s + c, d + c);
}

inline bool CpuConvertsToBfloat16() {
  static const bool has = __builtin_cpu_supports("avx512bf16");
  return has;
}
#endif

inline void RoundRow(int64_t cols, const float* s, uint16_t* d) {
#if defined(__AVX512F__)
  if (CpuConvertsToBfloat16()) {
    RoundRowNative(cols, s, d);
    return;
  }
#endif
  RoundRowPortable(cols, s, d);
}

}  // namespace ssli::nets::kernels::internal
