// GroupNorm forward/backward of kernels.h (SPEC §5: GroupNorm with one group
// = LayerNorm over channels, over C x L after a Conv1d), fused with the
// residual add and ReLU that follow it everywhere in LaneGCN.
//
// Every (sample, group) block is contiguous in memory: a block is either
// `rows_per_sample` whole rows (groups == 1) or one column group of one row
// (rows_per_sample == 1).
#include <omp.h>

#include <cmath>
#include <vector>

#include "nets/kernels/isa_kernels.h"
#include "nets/kernels/partial_sums.h"

namespace ssli::nets::kernels::SSLI_KERNEL_ISA {
namespace {

struct Blocks {
  int64_t count;       // number of (sample, group) blocks
  int64_t block_rows;  // rows of one block
  int64_t block_cols;  // columns of one block
  int64_t Base(int64_t b, int64_t cols, int64_t groups) const {
    return (b / groups) * block_rows * cols + (b % groups) * block_cols;
  }
  int64_t FirstColumn(int64_t b, int64_t groups) const { return (b % groups) * block_cols; }
};

Blocks BlocksOf(const GroupNormShape& s) {
  Blocks blocks;
  blocks.block_rows = s.rows_per_sample;
  blocks.block_cols = s.cols / s.groups;
  blocks.count = s.rows / s.rows_per_sample * s.groups;
  return blocks;
}

// One row of a block: xhat (stored when kStoreXhat) and y.
template <bool kStoreXhat, typename T>
inline void NormalizeRow(int64_t cols, const T* x, T mean, T inv, const T* g, const T* bt,
                         const T* res, bool relu, T* xhat, T* y) {
#pragma omp simd
  for (int64_t c = 0; c < cols; ++c) {
    const T h = (x[c] - mean) * inv;
    if constexpr (kStoreXhat) xhat[c] = h;
    T v = g[c] * h + bt[c];
    if (res) v += res[c];
    if (relu) v = v <= T(0) ? T(0) : v;  // NaN stays NaN (as Relu)
    y[c] = v;
  }
}

template <typename T>
void ForwardImpl(const GroupNormShape& s, const T* x, const T* gamma, const T* beta,
                 const T* residual, bool relu, T eps, T* xhat, T* inv_std, T* y) {
  const Blocks blocks = BlocksOf(s);
  const int64_t n = blocks.block_rows * blocks.block_cols;
#pragma omp parallel for schedule(static) if (internal::Parallel(s.rows * s.cols))
  for (int64_t b = 0; b < blocks.count; ++b) {
    const int64_t base = blocks.Base(b, s.cols, s.groups);
    const int64_t c0 = blocks.FirstColumn(b, s.groups);
    T sum = 0;
    for (int64_t r = 0; r < blocks.block_rows; ++r) {
      const T* xr = x + base + r * s.cols;
#pragma omp simd reduction(+ : sum)
      for (int64_t c = 0; c < blocks.block_cols; ++c) sum += xr[c];
    }
    const T mean = sum / T(n);
    T sq = 0;
    for (int64_t r = 0; r < blocks.block_rows; ++r) {
      const T* xr = x + base + r * s.cols;
#pragma omp simd reduction(+ : sq)
      for (int64_t c = 0; c < blocks.block_cols; ++c) sq += (xr[c] - mean) * (xr[c] - mean);
    }
    const T inv = T(1) / std::sqrt(sq / T(n) + eps);
    inv_std[b] = inv;
    for (int64_t r = 0; r < blocks.block_rows; ++r) {
      const int64_t o = base + r * s.cols;
      const T* res = residual ? residual + o : nullptr;
      if (xhat) {
        NormalizeRow<true>(blocks.block_cols, x + o, mean, inv, gamma + c0, beta + c0, res, relu,
                           xhat + o, y + o);
      } else {
        NormalizeRow<false>(blocks.block_cols, x + o, mean, inv, gamma + c0, beta + c0, res, relu,
                            static_cast<T*>(nullptr), y + o);
      }
    }
  }
}

template <typename T>
void BackwardImpl(const GroupNormShape& s, const T* dy, const T* y, const T* xhat, const T* inv_std,
                  const T* gamma, bool relu, T* dx, bool accumulate_dx, T* dresidual,
                  bool accumulate_residual, T* dgamma, T* dbeta) {
  const Blocks blocks = BlocksOf(s);
  const int64_t bc = blocks.block_cols;
  const int64_t n = blocks.block_rows * bc;
  const bool parallel = internal::Parallel(s.rows * s.cols);
  const int threads = parallel ? omp_get_max_threads() : 1;
  internal::PartialColumnSums<T> partial(threads, 2, s.cols);
#pragma omp parallel num_threads(threads) if (parallel)
  {
    const int t = omp_get_thread_num();
    T* pg = partial.Get(t, 0);
    T* pb = partial.Get(t, 1);
    // dz = dy masked by the ReLU, and dz * gamma, for one block.
    thread_local std::vector<T> dz_buffer, dg_buffer;
    dz_buffer.resize(n);
    dg_buffer.resize(n);
    T* dz = dz_buffer.data();
    T* dzg = dg_buffer.data();
#pragma omp for schedule(static)
    for (int64_t b = 0; b < blocks.count; ++b) {
      const int64_t base = blocks.Base(b, s.cols, s.groups);
      const int64_t c0 = blocks.FirstColumn(b, s.groups);
      const T* g = gamma + c0;
      T sum_d = 0;   // sum of dxhat = dz * gamma
      T sum_dh = 0;  // sum of dxhat * xhat
      for (int64_t r = 0; r < blocks.block_rows; ++r) {
        const int64_t o = base + r * s.cols;
        const T* dyr = dy + o;
        const T* yr = y + o;
        const T* hr = xhat + o;
        T* dzr = dz + r * bc;
        T* dzgr = dzg + r * bc;
        if (relu) {
#pragma omp simd
          for (int64_t c = 0; c < bc; ++c) dzr[c] = yr[c] > T(0) ? dyr[c] : T(0);
        } else {
#pragma omp simd
          for (int64_t c = 0; c < bc; ++c) dzr[c] = dyr[c];
        }
        T* pgr = pg + c0;
        T* pbr = pb + c0;
#pragma omp simd reduction(+ : sum_d, sum_dh)
        for (int64_t c = 0; c < bc; ++c) {
          pgr[c] += dzr[c] * hr[c];
          pbr[c] += dzr[c];
          dzgr[c] = dzr[c] * g[c];
          sum_d += dzgr[c];
          sum_dh += dzgr[c] * hr[c];
        }
        if (dresidual) {
          T* dres = dresidual + o;
          if (accumulate_residual) {
#pragma omp simd
            for (int64_t c = 0; c < bc; ++c) dres[c] += dzr[c];
          } else {
#pragma omp simd
            for (int64_t c = 0; c < bc; ++c) dres[c] = dzr[c];
          }
        }
      }
      if (dx == nullptr) continue;
      const T inv = inv_std[b];
      const T m1 = inv * sum_d / T(n);
      const T m2 = inv * sum_dh / T(n);
      for (int64_t r = 0; r < blocks.block_rows; ++r) {
        const int64_t o = base + r * s.cols;
        const T* hr = xhat + o;
        const T* dzgr = dzg + r * bc;
        T* dxr = dx + o;
        if (accumulate_dx) {
#pragma omp simd
          for (int64_t c = 0; c < bc; ++c) dxr[c] += inv * dzgr[c] - m1 - hr[c] * m2;
        } else {
#pragma omp simd
          for (int64_t c = 0; c < bc; ++c) dxr[c] = inv * dzgr[c] - m1 - hr[c] * m2;
        }
      }
    }
  }
  if (dgamma) partial.ReduceInto(0, dgamma);
  if (dbeta) partial.ReduceInto(1, dbeta);
}

}  // namespace

#define SSLI_DEFINE_GROUP_NORM(T)                                                                \
  void GroupNormForward(const GroupNormShape& shape, const T* x, const T* gamma, const T* beta,  \
                        const T* residual, bool relu, T eps, T* xhat, T* inv_std, T* y) {        \
    ForwardImpl(shape, x, gamma, beta, residual, relu, eps, xhat, inv_std, y);                   \
  }                                                                                              \
  void GroupNormBackward(const GroupNormShape& shape, const T* dy, const T* y, const T* xhat,    \
                         const T* inv_std, const T* gamma, bool relu, T* dx, bool accumulate_dx, \
                         T* dresidual, bool accumulate_residual, T* dgamma, T* dbeta) {          \
    BackwardImpl(shape, dy, y, xhat, inv_std, gamma, relu, dx, accumulate_dx, dresidual,         \
                 accumulate_residual, dgamma, dbeta);                                            \
  }

SSLI_DEFINE_GROUP_NORM(float)
SSLI_DEFINE_GROUP_NORM(double)

}  // namespace ssli::nets::kernels::SSLI_KERNEL_ISA
