// GroupNorm forward/backward of kernels.h (SPEC §5: GroupNorm with one group
// = LayerNorm over channels, over C x L after a Conv1d), fused with the
// residual add and ReLU that follow it everywhere in LaneGCN.
//
// Every (sample, group) block is contiguous in memory: a block is either
// `rows_per_sample` whole rows (groups == 1) or one column group of one row
// (rows_per_sample == 1).
#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "nets/kernels/block_sums.h"
#include "nets/kernels/isa_kernels.h"
#include "nets/kernels/parallel_loops.h"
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

// The statistics of several blocks at once (BlockStatistics), each summed
// in the order that the one-block `#pragma omp simd reduction` loops
// (ForwardImpl, still used for double) compiled to for float on this ISA,
// as read from their disassembly, so that every output keeps its bits: per
// row, kLanes partial sums (lane l adds the row's columns l, l + kLanes, ...
// in turn, starting from zero), the columns past the last whole vector
// added to lane 0 in turn, then the lanes added to the block's running
// total in lane order; the squared deviations accumulated with fused
// multiply-adds, as the compiler contracted them there. One block's sums
// are a chain of dependent additions; interleaving independent blocks
// overlaps their latencies (docs/kernels.md, "Where an evaluation's time
// goes"; tests/nets/group_norm_kernel_test.cc models the order).
#if defined(__AVX512F__)
constexpr int64_t kVectorBytes = 64;  // -mprefer-vector-width=512 (CMakeLists.txt)
#else
constexpr int64_t kVectorBytes = 32;
#endif
constexpr int64_t kLanes = kVectorBytes / static_cast<int64_t>(sizeof(float));
constexpr int kMaxBlocks = 8;

// total[j] += the sum of one row of block j (or of its squared deviations
// from mean[j] when kSquares), in the order described above.
template <bool kSquares, int kBlocks>
inline void AddRowSums(int64_t cols, const float* const* rows, const float* mean, float* total) {
  float lane[kBlocks][kLanes] = {};
  int64_t c = 0;
  for (; c + kLanes <= cols; c += kLanes) {
    for (int j = 0; j < kBlocks; ++j) {
      const float* x = rows[j] + c;
      if constexpr (kSquares) {
#pragma omp simd
        for (int64_t l = 0; l < kLanes; ++l) {
          const float d = x[l] - mean[j];
          lane[j][l] = std::fma(d, d, lane[j][l]);
        }
      } else {
#pragma omp simd
        for (int64_t l = 0; l < kLanes; ++l) lane[j][l] += x[l];
      }
    }
  }
  for (; c < cols; ++c) {
    for (int j = 0; j < kBlocks; ++j) {
      if constexpr (kSquares) {
        const float d = rows[j][c] - mean[j];
        lane[j][0] = std::fma(d, d, lane[j][0]);
      } else {
        lane[j][0] += rows[j][c];
      }
    }
  }
  for (int64_t l = 0; l < kLanes; ++l)
    for (int j = 0; j < kBlocks; ++j) total[j] += lane[j][l];
}

// mean and inv_std of blocks b0 .. b0 + 7 with whole vectors only
// (block_sums.h): the same sums as BlockStatistics<8>, in registers.
inline void VectorBlockStatistics(const GroupNormShape& s, const Blocks& blocks, int64_t b0,
                                  const float* x, float eps, float* mean, float* inv) {
  const float n = float(blocks.block_rows * blocks.block_cols);
  const float* rows[8];
  __m256 total = _mm256_setzero_ps();
  for (int64_t r = 0; r < blocks.block_rows; ++r) {
    for (int j = 0; j < 8; ++j) rows[j] = x + blocks.Base(b0 + j, s.cols, s.groups) + r * s.cols;
    total = internal::AddRowsOf8Blocks<false>(blocks.block_cols, rows, nullptr, total);
  }
  _mm256_storeu_ps(mean, _mm256_div_ps(total, _mm256_set1_ps(n)));
  __m256 sq = _mm256_setzero_ps();
  for (int64_t r = 0; r < blocks.block_rows; ++r) {
    for (int j = 0; j < 8; ++j) rows[j] = x + blocks.Base(b0 + j, s.cols, s.groups) + r * s.cols;
    sq = internal::AddRowsOf8Blocks<true>(blocks.block_cols, rows, mean, sq);
  }
  // 1 / sqrt(sq / n + eps), each operation correctly rounded as the scalar one.
  const __m256 var = _mm256_add_ps(_mm256_div_ps(sq, _mm256_set1_ps(n)), _mm256_set1_ps(eps));
  _mm256_storeu_ps(inv, _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_sqrt_ps(var)));
}

// mean and inv_std of blocks b0 .. b0 + kBlocks - 1.
template <int kBlocks>
inline void BlockStatistics(const GroupNormShape& s, const Blocks& blocks, int64_t b0,
                            const float* x, float eps, float* mean, float* inv) {
  const int64_t n = blocks.block_rows * blocks.block_cols;
  const float* rows[kBlocks];
  float total[kBlocks] = {};
  for (int64_t r = 0; r < blocks.block_rows; ++r) {
    for (int j = 0; j < kBlocks; ++j)
      rows[j] = x + blocks.Base(b0 + j, s.cols, s.groups) + r * s.cols;
    AddRowSums<false, kBlocks>(blocks.block_cols, rows, nullptr, total);
  }
  for (int j = 0; j < kBlocks; ++j) mean[j] = total[j] / float(n);
  float sq[kBlocks] = {};
  for (int64_t r = 0; r < blocks.block_rows; ++r) {
    for (int j = 0; j < kBlocks; ++j)
      rows[j] = x + blocks.Base(b0 + j, s.cols, s.groups) + r * s.cols;
    AddRowSums<true, kBlocks>(blocks.block_cols, rows, mean, sq);
  }
  for (int j = 0; j < kBlocks; ++j) inv[j] = 1.0f / std::sqrt(sq[j] / float(n) + eps);
}

template <typename T>
void NormalizeBlock(const GroupNormShape& s, const Blocks& blocks, int64_t b, const T* x,
                    const T* gamma, const T* beta, const T* residual, bool relu, T mean, T inv,
                    T* xhat, T* y) {
  const int64_t base = blocks.Base(b, s.cols, s.groups);
  const int64_t c0 = blocks.FirstColumn(b, s.groups);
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

// NormalizeBlock for blocks of whole vectors (block_sums.h).
template <bool kStoreXhat>
void NormalizeBlockVectors(const GroupNormShape& s, const Blocks& blocks, int64_t b, const float* x,
                           const float* gamma, const float* beta, const float* residual, bool relu,
                           float mean, float inv, float* xhat, float* y) {
  const int64_t base = blocks.Base(b, s.cols, s.groups);
  const int64_t c0 = blocks.FirstColumn(b, s.groups);
  const int64_t bc = blocks.block_cols;
  for (int64_t r = 0; r < blocks.block_rows; ++r) {
    const int64_t o = base + r * s.cols;
    float* h = kStoreXhat ? xhat + o : nullptr;
    const float* g = gamma + c0;
    const float* bt = beta + c0;
    if (residual && relu) {
      internal::NormalizeRowVectors<kStoreXhat, true, true>(bc, x + o, mean, inv, g, bt,
                                                            residual + o, h, y + o);
    } else if (residual) {
      internal::NormalizeRowVectors<kStoreXhat, true, false>(bc, x + o, mean, inv, g, bt,
                                                             residual + o, h, y + o);
    } else if (relu) {
      internal::NormalizeRowVectors<kStoreXhat, false, true>(bc, x + o, mean, inv, g, bt, nullptr,
                                                             h, y + o);
    } else {
      internal::NormalizeRowVectors<kStoreXhat, false, false>(bc, x + o, mean, inv, g, bt, nullptr,
                                                              h, y + o);
    }
  }
}

template <typename T>
void ForwardImpl(const GroupNormShape& s, const T* x, const T* gamma, const T* beta,
                 const T* residual, bool relu, T eps, T* xhat, T* inv_std, T* y) {
  const Blocks blocks = BlocksOf(s);
  const int64_t n = blocks.block_rows * blocks.block_cols;
  internal::ForEach(internal::Parallel(s.rows * s.cols), blocks.count, [&](int64_t b) {
    const int64_t base = blocks.Base(b, s.cols, s.groups);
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
    NormalizeBlock(s, blocks, b, x, gamma, beta, residual, relu, mean, inv, xhat, y);
  });
}

// float: kMaxBlocks blocks at a time (BlockStatistics), the same bits.
template <>
void ForwardImpl(const GroupNormShape& s, const float* x, const float* gamma, const float* beta,
                 const float* residual, bool relu, float eps, float* xhat, float* inv_std,
                 float* y) {
  const Blocks blocks = BlocksOf(s);
  const int64_t batches = (blocks.count + kMaxBlocks - 1) / kMaxBlocks;
  // Blocks of whole vectors go through block_sums.h, the same operations in registers.
  const bool vectors = blocks.block_cols % internal::kBlockSumLanes == 0;
  const auto normalize_vectors = [&](int64_t b, float mean, float inv) {
    if (xhat) {
      NormalizeBlockVectors<true>(s, blocks, b, x, gamma, beta, residual, relu, mean, inv, xhat, y);
    } else {
      NormalizeBlockVectors<false>(s, blocks, b, x, gamma, beta, residual, relu, mean, inv, xhat,
                                   y);
    }
  };
  internal::ForEach(internal::Parallel(s.rows * s.cols), batches, [&](int64_t batch) {
    const int64_t b0 = batch * kMaxBlocks;
    const int k = static_cast<int>(std::min<int64_t>(kMaxBlocks, blocks.count - b0));
    float mean[kMaxBlocks], inv[kMaxBlocks];
    if (k == kMaxBlocks && vectors) {
      VectorBlockStatistics(s, blocks, b0, x, eps, mean, inv);
    } else if (k == kMaxBlocks) {
      BlockStatistics<kMaxBlocks>(s, blocks, b0, x, eps, mean, inv);
    } else {
      for (int j = 0; j < k; ++j) BlockStatistics<1>(s, blocks, b0 + j, x, eps, mean + j, inv + j);
    }
    for (int j = 0; j < k; ++j) inv_std[b0 + j] = inv[j];
    if (vectors) {
      for (int j = 0; j < k; ++j) normalize_vectors(b0 + j, mean[j], inv[j]);
    } else {
      for (int j = 0; j < k; ++j)
        NormalizeBlock(s, blocks, b0 + j, x, gamma, beta, residual, relu, mean[j], inv[j], xhat, y);
    }
  });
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
  // dx of one row of a block: inv * dxhat - m1 - xhat * m2, with m1 and m2
  // the block's mean dxhat and mean dxhat * xhat, times inv.
  const auto dx_row = [&](int64_t o, const T* dzgr, T inv, T m1, T m2) {
    const T* hr = xhat + o;
    T* dxr = dx + o;
    if (accumulate_dx) {
#pragma omp simd
      for (int64_t c = 0; c < bc; ++c) dxr[c] += inv * dzgr[c] - m1 - hr[c] * m2;
    } else {
#pragma omp simd
      for (int64_t c = 0; c < bc; ++c) dxr[c] = inv * dzgr[c] - m1 - hr[c] * m2;
    }
  };
  // Blocks [b, b + count) of one row each, count <= 8 (float, block_cols a
  // multiple of kBlockSumLanes): the one-block loop's operations below, in
  // the order GCC compiles that loop to, except that its reduction adds each
  // row's lane partials to the block's sums one lane after another (two
  // chains of dependent additions per row) and here 8 blocks' lanes are
  // added side by side (block_sums.h, AddLanesInOrder). Every such block
  // takes this path, so its bits do not depend on how a compiler lowers an
  // `omp simd` reduction (clang's differs); docs/kernels.md, "GroupNorm
  // backward".
  const auto OneRowBlocks = [&](int64_t b, int count, T* pg, T* pb, T* dzg) {
    if constexpr (std::is_same_v<T, float>) {
      using internal::LaneVector;
      LaneVector lane_d[8], lane_dh[8];
      int64_t base[8];
      for (int j = count; j < 8; ++j) lane_d[j] = lane_dh[j] = internal::LaneZero();
      for (int j = 0; j < count; ++j) {
        const int64_t o = blocks.Base(b + j, s.cols, s.groups);
        const int64_t c0 = blocks.FirstColumn(b + j, s.groups);
        base[j] = o;
        LaneVector d = internal::LaneZero(), dh = internal::LaneZero();
        T* dzgr = dzg + j * bc;
        for (int64_t c = 0; c < bc; c += internal::kBlockSumLanes) {
          LaneVector z = internal::LaneLoad(dy + o + c);
          if (relu) z = internal::LaneWherePositive(internal::LaneLoad(y + o + c), z);
          const LaneVector h = internal::LaneLoad(xhat + o + c);
          internal::LaneStore(pg + c0 + c,
                              internal::LaneFma(z, h, internal::LaneLoad(pg + c0 + c)));
          internal::LaneStore(pb + c0 + c, internal::LaneAdd(internal::LaneLoad(pb + c0 + c), z));
          const LaneVector zg = internal::LaneMul(z, internal::LaneLoad(gamma + c0 + c));
          internal::LaneStore(dzgr + c, zg);
          d = internal::LaneAdd(d, zg);
          dh = internal::LaneFma(zg, h, dh);
          if (dresidual) {
            T* dres = dresidual + o + c;
            internal::LaneStore(
                dres, accumulate_residual ? internal::LaneAdd(internal::LaneLoad(dres), z) : z);
          }
        }
        lane_d[j] = d;
        lane_dh[j] = dh;
      }
      if (dx == nullptr) return;
      alignas(32) float sum_d[8], sum_dh[8];
      _mm256_store_ps(sum_d, internal::AddLanesInOrder(lane_d, _mm256_setzero_ps()));
      _mm256_store_ps(sum_dh, internal::AddLanesInOrder(lane_dh, _mm256_setzero_ps()));
      for (int j = 0; j < count; ++j) {
        const T inv = inv_std[b + j];
        dx_row(base[j], dzg + j * bc, inv, inv * sum_d[j] / T(n), inv * sum_dh[j] / T(n));
      }
    }
  };
  // Thread t's blocks [begin, end), its partial sums in partial.Get(t, .).
  const auto backward_blocks = [&](int t, int64_t begin, int64_t end) {
    T* pg = partial.Get(t, 0);
    T* pb = partial.Get(t, 1);
    // dz = dy masked by the ReLU, and dz * gamma, for one block.
    thread_local std::vector<T> dz_buffer, dg_buffer;
    dz_buffer.resize(n);
    dg_buffer.resize(std::max<int64_t>(n, 8 * bc));
    T* dz = dz_buffer.data();
    T* dzg = dg_buffer.data();
    int64_t b = begin;
    if constexpr (std::is_same_v<T, float>) {
      if (blocks.block_rows == 1 && bc % internal::kBlockSumLanes == 0) {
        for (; b < end; b += 8)
          OneRowBlocks(b, static_cast<int>(std::min<int64_t>(8, end - b)), pg, pb, dzg);
      }
    }
    for (; b < end; ++b) {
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
        dx_row(base + r * s.cols, dzg + r * bc, inv, m1, m2);
      }
    }
  };
  internal::ForThreadRanges(parallel, threads, blocks.count, backward_blocks);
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
