// Element-wise, broadcast and row-indexing kernels of kernels.h.
#include <omp.h>

#include <cstring>

#include "nets/kernels/isa_kernels.h"
#include "nets/kernels/parallel_loops.h"
#include "nets/kernels/partial_sums.h"
#include "nets/kernels/prefetch.h"

namespace ssli::nets::kernels::SSLI_KERNEL_ISA {
namespace {

using internal::kPrefetchRows;
using internal::PrefetchRow;

using internal::ForEach;
using internal::ForRanges;
using internal::Parallel;

template <typename T>
void ReluImpl(int64_t n, const T* x, T* y) {
  ForRanges(Parallel(n), n, [&](int64_t begin, int64_t end) {
#pragma omp simd
    for (int64_t i = begin; i < end; ++i) y[i] = x[i] <= T(0) ? T(0) : x[i];  // NaN stays NaN
  });
}

// dy[i] is loaded on every i, also where y[i] <= 0: read only where selected,
// its load (and that of the captured pointer dy) is conditional, and GCC 12
// then leaves the loop scalar with a branch per value -- 4.7 ns per value on
// random signs, against 0.23 vectorised (docs/kernels.md, "ReLU backward").
template <typename T>
void ReluBackwardImpl(int64_t n, const T* y, const T* dy, T* dx, bool accumulate) {
  ForRanges(Parallel(n), n, [&](int64_t begin, int64_t end) {
    if (accumulate) {
#pragma omp simd
      for (int64_t i = begin; i < end; ++i) {
        const T g = dy[i];
        dx[i] += y[i] > T(0) ? g : T(0);
      }
    } else {
#pragma omp simd
      for (int64_t i = begin; i < end; ++i) {
        const T g = dy[i];
        dx[i] = y[i] > T(0) ? g : T(0);
      }
    }
  });
}

template <typename T>
void ScaleImpl(int64_t n, T scale, const T* src, T* dst, bool accumulate) {
  ForRanges(Parallel(n), n, [&](int64_t begin, int64_t end) {
    if (accumulate) {
#pragma omp simd
      for (int64_t i = begin; i < end; ++i) dst[i] += scale * src[i];
    } else {
#pragma omp simd
      for (int64_t i = begin; i < end; ++i) dst[i] = scale * src[i];
    }
  });
}

template <typename T>
void AddImpl(int64_t n, const T* a, const T* b, T* y) {
  ForRanges(Parallel(n), n, [&](int64_t begin, int64_t end) {
#pragma omp simd
    for (int64_t i = begin; i < end; ++i) y[i] = a[i] + b[i];
  });
}

// y = x + b broadcast over rows, then max(., 0) when kRelu.
template <bool kRelu, typename T>
void AddRowVectorImpl(int64_t rows, int64_t cols, const T* x, const T* b, T* y) {
  ForEach(Parallel(rows * cols), rows, [&](int64_t r) {
    const T* xr = x + r * cols;
    T* yr = y + r * cols;
#pragma omp simd
    for (int64_t c = 0; c < cols; ++c) {
      const T v = xr[c] + b[c];
      yr[c] = kRelu && v <= T(0) ? T(0) : v;  // as ReluImpl: NaN stays NaN
    }
  });
}

template <typename T>
void ColumnSumsImpl(int64_t rows, int64_t cols, const T* x, int64_t ldx, T* out, bool accumulate) {
  if (!accumulate) std::memset(out, 0, sizeof(T) * cols);
  const bool parallel = Parallel(rows * cols);
  const int threads = parallel ? omp_get_max_threads() : 1;
  internal::PartialColumnSums<T> partial(threads, 1, cols);
  internal::ForThreadRanges(parallel, threads, rows, [&](int thread, int64_t begin, int64_t end) {
    T* p = partial.Get(thread, 0);
    for (int64_t r = begin; r < end; ++r) {
      const T* xr = x + r * ldx;
#pragma omp simd
      for (int64_t c = 0; c < cols; ++c) p[c] += xr[c];
    }
  });
  partial.ReduceInto(0, out);
}

template <typename T>
void GatherRowsImpl(int64_t n, int64_t cols, const T* src, int64_t lds, const int32_t* index,
                    T* dst, int64_t ldd, bool accumulate) {
  ForEach(Parallel(n * cols), n, [&](int64_t i) {
    if (i + kPrefetchRows < n)
      PrefetchRow(src + static_cast<int64_t>(index[i + kPrefetchRows]) * lds, cols);
    const T* s = src + static_cast<int64_t>(index[i]) * lds;
    T* d = dst + i * ldd;
    if (accumulate) {
#pragma omp simd
      for (int64_t c = 0; c < cols; ++c) d[c] += s[c];
    } else {
      std::memcpy(d, s, sizeof(T) * cols);
    }
  });
}

template <typename T>
void ScatterAddRowsImpl(int64_t n, int64_t cols, const T* src, int64_t lds, const int32_t* index,
                        T* dst, int64_t ldd) {
  for (int64_t i = 0; i < n; ++i) {
    if (i + kPrefetchRows < n)
      PrefetchRow<true>(dst + static_cast<int64_t>(index[i + kPrefetchRows]) * ldd, cols);
    const T* s = src + i * lds;
    T* d = dst + static_cast<int64_t>(index[i]) * ldd;
#pragma omp simd
    for (int64_t c = 0; c < cols; ++c) d[c] += s[c];
  }
}

template <typename T>
void SegmentSumRowsImpl(int64_t rows, int64_t cols, const T* src, int64_t lds,
                        const int32_t* offsets, const int32_t* index, T* dst, int64_t ldd,
                        bool accumulate) {
  const int64_t work = (static_cast<int64_t>(offsets[rows]) + rows) * cols;
  ForEach(Parallel(work), rows, [&](int64_t r) {
    if (r + kPrefetchRows < rows) {
      for (int32_t p = offsets[r + kPrefetchRows]; p < offsets[r + kPrefetchRows + 1]; ++p)
        PrefetchRow(src + static_cast<int64_t>(index[p]) * lds, cols);
    }
    T* d = dst + r * ldd;
    int32_t e = offsets[r];
    const int32_t end = offsets[r + 1];
    if (!accumulate) {
      // The first term is copied (or the row zeroed): no separate clearing pass.
      if (e == end) {
        std::memset(d, 0, sizeof(T) * cols);
        return;
      }
      std::memcpy(d, src + static_cast<int64_t>(index[e]) * lds, sizeof(T) * cols);
      ++e;
    }
    for (; e < end; ++e) {
      const T* s = src + static_cast<int64_t>(index[e]) * lds;
#pragma omp simd
      for (int64_t c = 0; c < cols; ++c) d[c] += s[c];
    }
  });
}

}  // namespace

#define SSLI_DEFINE_ELEMENTWISE(T)                                                                \
  void Relu(int64_t n, const T* x, T* y) { ReluImpl(n, x, y); }                                   \
  void ReluBackward(int64_t n, const T* y, const T* dy, T* dx, bool accumulate) {                 \
    ReluBackwardImpl(n, y, dy, dx, accumulate);                                                   \
  }                                                                                               \
  void Scale(int64_t n, T scale, const T* src, T* dst, bool accumulate) {                         \
    ScaleImpl(n, scale, src, dst, accumulate);                                                    \
  }                                                                                               \
  void Add(int64_t n, const T* a, const T* b, T* y) { AddImpl(n, a, b, y); }                      \
  void AddRowVector(int64_t rows, int64_t cols, const T* x, const T* b, T* y) {                   \
    AddRowVectorImpl<false>(rows, cols, x, b, y);                                                 \
  }                                                                                               \
  void AddRowVectorRelu(int64_t rows, int64_t cols, const T* x, const T* b, T* y) {               \
    AddRowVectorImpl<true>(rows, cols, x, b, y);                                                  \
  }                                                                                               \
  void ColumnSums(int64_t rows, int64_t cols, const T* x, int64_t ldx, T* out, bool accumulate) { \
    ColumnSumsImpl(rows, cols, x, ldx, out, accumulate);                                          \
  }                                                                                               \
  void GatherRows(int64_t n, int64_t cols, const T* src, int64_t lds, const int32_t* index,       \
                  T* dst, int64_t ldd, bool accumulate) {                                         \
    GatherRowsImpl(n, cols, src, lds, index, dst, ldd, accumulate);                               \
  }                                                                                               \
  void ScatterAddRows(int64_t n, int64_t cols, const T* src, int64_t lds, const int32_t* index,   \
                      T* dst, int64_t ldd) {                                                      \
    ScatterAddRowsImpl(n, cols, src, lds, index, dst, ldd);                                       \
  }                                                                                               \
  void SegmentSumRows(int64_t rows, int64_t cols, const T* src, int64_t lds,                      \
                      const int32_t* offsets, const int32_t* index, T* dst, int64_t ldd,          \
                      bool accumulate) {                                                          \
    SegmentSumRowsImpl(rows, cols, src, lds, offsets, index, dst, ldd, accumulate);               \
  }

SSLI_DEFINE_ELEMENTWISE(float)
SSLI_DEFINE_ELEMENTWISE(double)

}  // namespace ssli::nets::kernels::SSLI_KERNEL_ISA
