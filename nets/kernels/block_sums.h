// The statistics of 8 GroupNorm blocks at once, in vector registers
// (group_norm.cc), with every sum in the order of the one-block loops that
// fixed GroupNorm's bits (group_norm.cc, "The statistics of several blocks";
// tests/nets/group_norm_kernel_test.cc models it): per row of a block one
// partial sum per vector lane, then the lanes added to the block's running
// total in lane order. The 8 blocks' running totals are one 8-float vector,
// so "add lane l of every block" is one vector addition once the 8 blocks'
// lane vectors are transposed (Transpose8x8): the same additions, in the same
// order, for 8 blocks side by side. Requires block_cols % kLanes == 0 (no
// columns past the last whole vector). Internal to the ISA kernels.
#pragma once

#include <immintrin.h>

#include <cstdint>

namespace ssli::nets::kernels::internal {

// The 8 x 8 transpose of r[0..7] in place: afterwards r[k][j] is the old
// r[j][k].
inline void Transpose8x8(__m256 r[8]) {
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
  const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
  const __m256 u0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 u1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 u2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 u3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 u4 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 u5 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 u6 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 u7 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(3, 2, 3, 2));
  r[0] = _mm256_permute2f128_ps(u0, u4, 0x20);
  r[1] = _mm256_permute2f128_ps(u1, u5, 0x20);
  r[2] = _mm256_permute2f128_ps(u2, u6, 0x20);
  r[3] = _mm256_permute2f128_ps(u3, u7, 0x20);
  r[4] = _mm256_permute2f128_ps(u0, u4, 0x31);
  r[5] = _mm256_permute2f128_ps(u1, u5, 0x31);
  r[6] = _mm256_permute2f128_ps(u2, u6, 0x31);
  r[7] = _mm256_permute2f128_ps(u3, u7, 0x31);
}

#if defined(__AVX512F__)
constexpr int64_t kBlockSumLanes = 16;
using LaneVector = __m512;
inline LaneVector LaneZero() { return _mm512_setzero_ps(); }
inline LaneVector LaneLoad(const float* p) { return _mm512_loadu_ps(p); }
inline LaneVector LaneAdd(LaneVector a, LaneVector b) { return _mm512_add_ps(a, b); }
inline LaneVector LaneSub(LaneVector a, LaneVector b) { return _mm512_sub_ps(a, b); }
inline LaneVector LaneFma(LaneVector a, LaneVector b, LaneVector c) {
  return _mm512_fmadd_ps(a, b, c);
}
inline LaneVector LaneBroadcast(float v) { return _mm512_set1_ps(v); }
inline LaneVector LaneMul(LaneVector a, LaneVector b) { return _mm512_mul_ps(a, b); }
inline void LaneStore(float* p, LaneVector v) { _mm512_storeu_ps(p, v); }
// v <= 0 ? 0 : v, NaN kept (Relu).
inline LaneVector LaneRelu(LaneVector v) {
  return _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(v, _mm512_setzero_ps(), _CMP_NLE_UQ), v);
}
// y > 0 ? v : 0 (y NaN: 0), ReluBackward's select.
inline LaneVector LaneWherePositive(LaneVector y, LaneVector v) {
  return _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(y, _mm512_setzero_ps(), _CMP_GT_OQ), v);
}
// total[j] += lane[j][0], += lane[j][1], ... (lane order) for j = 0..7.
// GCC 12's 512-to-256-bit intrinsics start from _mm256_undefined_ps(), which
// its -Wuninitialized reports; the value is fully defined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
inline __m256 AddLanesInOrder(const LaneVector lane[8], __m256 total) {
  __m256 low[8], high[8];
  for (int j = 0; j < 8; ++j) {
    low[j] = _mm512_castps512_ps256(lane[j]);
    high[j] = _mm512_extractf32x8_ps(lane[j], 1);  // lanes 8..15
  }
  Transpose8x8(low);
  Transpose8x8(high);
  for (int l = 0; l < 8; ++l) total = _mm256_add_ps(total, low[l]);
  for (int l = 0; l < 8; ++l) total = _mm256_add_ps(total, high[l]);
  return total;
}
#pragma GCC diagnostic pop
#else
constexpr int64_t kBlockSumLanes = 8;
using LaneVector = __m256;
inline LaneVector LaneZero() { return _mm256_setzero_ps(); }
inline LaneVector LaneLoad(const float* p) { return _mm256_loadu_ps(p); }
inline LaneVector LaneAdd(LaneVector a, LaneVector b) { return _mm256_add_ps(a, b); }
inline LaneVector LaneSub(LaneVector a, LaneVector b) { return _mm256_sub_ps(a, b); }
inline LaneVector LaneFma(LaneVector a, LaneVector b, LaneVector c) {
  return _mm256_fmadd_ps(a, b, c);
}
inline LaneVector LaneBroadcast(float v) { return _mm256_set1_ps(v); }
inline LaneVector LaneMul(LaneVector a, LaneVector b) { return _mm256_mul_ps(a, b); }
inline void LaneStore(float* p, LaneVector v) { _mm256_storeu_ps(p, v); }
inline LaneVector LaneRelu(LaneVector v) {
  return _mm256_and_ps(_mm256_cmp_ps(v, _mm256_setzero_ps(), _CMP_NLE_UQ), v);
}
inline LaneVector LaneWherePositive(LaneVector y, LaneVector v) {
  return _mm256_and_ps(_mm256_cmp_ps(y, _mm256_setzero_ps(), _CMP_GT_OQ), v);
}
inline __m256 AddLanesInOrder(const LaneVector lane[8], __m256 total) {
  __m256 t[8];
  for (int j = 0; j < 8; ++j) t[j] = lane[j];
  Transpose8x8(t);
  for (int l = 0; l < 8; ++l) total = _mm256_add_ps(total, t[l]);
  return total;
}
#endif

// The 8 blocks' running totals after adding one row of each: row j starts
// at rows[j] and has `cols` values (a multiple of kBlockSumLanes). With
// kSquares the squared deviations from mean[j] (fused multiply-adds),
// otherwise the values.
template <bool kSquares>
inline __m256 AddRowsOf8Blocks(int64_t cols, const float* const rows[8], const float mean[8],
                               __m256 total) {
  LaneVector lane[8], m[8];
  for (int j = 0; j < 8; ++j) {
    lane[j] = LaneZero();
    if constexpr (kSquares) m[j] = LaneBroadcast(mean[j]);
  }
  for (int64_t c = 0; c < cols; c += kBlockSumLanes) {
    for (int j = 0; j < 8; ++j) {
      const LaneVector x = LaneLoad(rows[j] + c);
      if constexpr (kSquares) {
        const LaneVector d = LaneSub(x, m[j]);
        lane[j] = LaneFma(d, d, lane[j]);
      } else {
        lane[j] = LaneAdd(lane[j], x);
      }
    }
  }
  return AddLanesInOrder(lane, total);
}

// One row of a block normalised, as group_norm.cc's NormalizeRow (the same
// operations: h = (x - mean) * inv, y = fma(g, h, beta) [+ residual] [ReLU]).
template <bool kStoreXhat, bool kResidual, bool kRelu>
inline void NormalizeRowVectors(int64_t cols, const float* x, float mean, float inv, const float* g,
                                const float* bt, const float* res, float* xhat, float* y) {
  const LaneVector m = LaneBroadcast(mean), s = LaneBroadcast(inv);
  for (int64_t c = 0; c < cols; c += kBlockSumLanes) {
    const LaneVector h = LaneMul(LaneSub(LaneLoad(x + c), m), s);
    if constexpr (kStoreXhat) LaneStore(xhat + c, h);
    LaneVector v = LaneFma(LaneLoad(g + c), h, LaneLoad(bt + c));
    if constexpr (kResidual) v = LaneAdd(v, LaneLoad(res + c));
    if constexpr (kRelu) v = LaneRelu(v);
    LaneStore(y + c, v);
  }
}

}  // namespace ssli::nets::kernels::internal
