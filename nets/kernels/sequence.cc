// Im2Col1d / Col2Im1d / Im2Col1dToBfloat16 of kernels.h.
#include <cstring>

#include "nets/kernels/bfloat16_bits.h"
#include "nets/kernels/isa_kernels.h"
#include "nets/kernels/partial_sums.h"

namespace ssli::nets::kernels::SSLI_KERNEL_ISA {
namespace {

// cols = the columns of x, each value passed through `convert` (the float
// value itself, or its bfloat16 bits).
template <typename T, typename Out, typename Convert>
void Im2ColImpl(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,
                int64_t padding, int64_t out_steps, const T* x, Out* cols, Convert convert) {
  const int64_t width = c * kernel;
#pragma omp parallel for schedule(static) if (internal::Parallel(n * out_steps * width))
  for (int64_t s = 0; s < n; ++s) {
    for (int64_t l = 0; l < out_steps; ++l) {
      Out* row = cols + (s * out_steps + l) * width;
      for (int64_t k = 0; k < kernel; ++k) {
        const int64_t src = l * stride + k - padding;
        if (src < 0 || src >= steps) {
          for (int64_t ci = 0; ci < c; ++ci) row[ci * kernel + k] = convert(T(0));
          continue;
        }
        const T* xr = x + (s * steps + src) * c;
        for (int64_t ci = 0; ci < c; ++ci) row[ci * kernel + k] = convert(xr[ci]);
      }
    }
  }
}

template <typename T>
void Col2ImImpl(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,
                int64_t padding, int64_t out_steps, const T* cols, T* dx, bool accumulate) {
  const int64_t width = c * kernel;
  // Sequences own disjoint rows of dx: parallel over sequences.
#pragma omp parallel for schedule(static) if (internal::Parallel(n * out_steps * width))
  for (int64_t s = 0; s < n; ++s) {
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
  }
}

}  // namespace

#define SSLI_DEFINE_SEQUENCE(T)                                                                  \
  void Im2Col1d(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,             \
                int64_t padding, int64_t out_steps, const T* x, T* cols) {                       \
    Im2ColImpl(n, steps, c, kernel, stride, padding, out_steps, x, cols, [](T v) { return v; }); \
  }                                                                                              \
  void Col2Im1d(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,             \
                int64_t padding, int64_t out_steps, const T* cols, T* dx, bool accumulate) {     \
    Col2ImImpl(n, steps, c, kernel, stride, padding, out_steps, cols, dx, accumulate);           \
  }

SSLI_DEFINE_SEQUENCE(float)
SSLI_DEFINE_SEQUENCE(double)

void Im2Col1dToBfloat16(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,
                        int64_t padding, int64_t out_steps, const float* x, uint16_t* cols) {
  Im2ColImpl(n, steps, c, kernel, stride, padding, out_steps, x, cols,
             [](float v) { return internal::Bfloat16Bits(v); });  // inlined, unlike a pointer
}

}  // namespace ssli::nets::kernels::SSLI_KERNEL_ISA
