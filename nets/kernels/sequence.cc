// Im2Col1d / Col2Im1d / Im2Col1dToBfloat16 of kernels.h.
#include <cstring>
#include <vector>

#include "nets/kernels/bfloat16_row.h"
#include "nets/kernels/isa_kernels.h"
#include "nets/kernels/parallel_loops.h"

namespace ssli::nets::kernels::SSLI_KERNEL_ISA {
namespace {

// row[3 i + k] = tap_k[i]: the columns of a kernel-3 Conv1d (ActorNet's),
// written in order rather than as three strided passes.
template <typename V>
inline void Interleave3(int64_t c, const V* a, const V* b, const V* d, V* row) {
  for (int64_t i = 0; i < c; ++i) {
    row[3 * i] = a[i];
    row[3 * i + 1] = b[i];
    row[3 * i + 2] = d[i];
  }
}

// One column row: row[ci * kernel + k] = tap[k][ci].
template <typename V>
inline void ColumnRow(int64_t c, int64_t kernel, const V* const* tap, V* row) {
  if (kernel == 3) {
    Interleave3(c, tap[0], tap[1], tap[2], row);
    return;
  }
  for (int64_t k = 0; k < kernel; ++k)
    for (int64_t ci = 0; ci < c; ++ci) row[ci * kernel + k] = tap[k][ci];
}

// The columns of the sequences of x (n sequences of steps x c values):
// `source(s)` gives sequence s's values of type V (x itself, or a rounded
// copy), padding is V{} (+0.0f, or bfloat16 0x0000).
template <typename V, typename Source>
void Im2ColImpl(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,
                int64_t padding, int64_t out_steps, V* cols, Source source) {
  const int64_t width = c * kernel;
  // Sequences [begin, end), each thread with its own zero step and taps.
  const auto columns = [&](int64_t begin, int64_t end) {
    thread_local std::vector<V> zeros;
    zeros.assign(c, V{});
    std::vector<const V*> tap(kernel);
    for (int64_t s = begin; s < end; ++s) {
      const V* xs = source(s);
      for (int64_t l = 0; l < out_steps; ++l) {
        for (int64_t k = 0; k < kernel; ++k) {
          const int64_t src = l * stride + k - padding;
          tap[k] = src < 0 || src >= steps ? zeros.data() : xs + src * c;
        }
        ColumnRow(c, kernel, tap.data(), cols + (s * out_steps + l) * width);
      }
    }
  };
  internal::ForRanges(internal::Parallel(n * out_steps * width), n, columns);
}

template <typename T>
void Col2ImImpl(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,
                int64_t padding, int64_t out_steps, const T* cols, T* dx, bool accumulate) {
  const int64_t width = c * kernel;
  // Sequences own disjoint rows of dx: parallel over sequences.
  internal::ForEach(internal::Parallel(n * out_steps * width), n, [&](int64_t s) {
    if (!accumulate) std::memset(dx + s * steps * c, 0, sizeof(T) * steps * c);
    for (int64_t l = 0; l < out_steps; ++l) {
      const T* row = cols + (s * out_steps + l) * width;
      for (int64_t k = 0; k < kernel; ++k) {
        const int64_t src = l * stride + k - padding;
        if (src < 0 || src >= steps) continue;
        T* xr = dx + (s * steps + src) * c;
        for (int64_t ci = 0; ci < c; ++ci) xr[ci] += row[ci * kernel + k];
      }
    }
  });
}

}  // namespace

#define SSLI_DEFINE_SEQUENCE(T)                                                              \
  void Im2Col1d(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,         \
                int64_t padding, int64_t out_steps, const T* x, T* cols) {                   \
    Im2ColImpl(n, steps, c, kernel, stride, padding, out_steps, cols,                        \
               [&](int64_t s) { return x + s * steps * c; });                                \
  }                                                                                          \
  void Col2Im1d(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,         \
                int64_t padding, int64_t out_steps, const T* cols, T* dx, bool accumulate) { \
    Col2ImImpl(n, steps, c, kernel, stride, padding, out_steps, cols, dx, accumulate);       \
  }

SSLI_DEFINE_SEQUENCE(float)
SSLI_DEFINE_SEQUENCE(double)

// Im2ColImpl's columns of bfloat16 values: each sequence is rounded once
// (every value appears in up to `kernel` columns), then its rounded rows are
// interleaved. Rounding is per value, so the bits are those of rounding each
// column entry; padding is +0.0f, whose bits are 0x0000.
void Im2Col1dToBfloat16(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,
                        int64_t padding, int64_t out_steps, const float* x, uint16_t* cols) {
  Im2ColImpl(n, steps, c, kernel, stride, padding, out_steps, cols, [&](int64_t s) {
    thread_local std::vector<uint16_t> rounded;  // sequence s in bfloat16
    if (rounded.size() < static_cast<size_t>(steps * c)) rounded.resize(steps * c);
    const float* xs = x + s * steps * c;
    internal::RoundRow(steps * c, xs, rounded.data());
    return static_cast<const uint16_t*>(rounded.data());
  });
}

}  // namespace ssli::nets::kernels::SSLI_KERNEL_ISA
