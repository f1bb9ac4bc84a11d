// The kernels compiled once per instruction set, internal to the kernels
// library: every source listed as an ISA source in CMakeLists.txt is built
// twice, into libssli_nets_kernels_x86_64_v3.so (-march=x86-64-v3: AVX2,
// FMA) and libssli_nets_kernels_x86_64_v4.so (-march=x86-64-v4: AVX-512),
// with SSLI_KERNEL_ISA naming the namespace it defines. Two shared
// libraries rather than two object sets in one: each hides its inline and
// template instantiations (std::vector, ...), so the linker can never pick
// an AVX-512 copy for the AVX2 code. isa_dispatch.cc forwards kernels.h's
// functions to one of the two namespaces.
#pragma once

#include <cstdint>

#include "nets/kernels/kernels.h"

#define SSLI_DECLARE_ISA_NAMESPACE(isa)                                                            \
  namespace ssli::nets::kernels::isa {                                                             \
  SSLI_DECLARE_ISA_KERNELS(float)                                                                  \
  SSLI_DECLARE_ISA_KERNELS(double)                                                                 \
  /* Gemm's products with 1 <= k <= kThinGemmMaxK (thin_gemm.h). */                                \
  SSLI_KERNEL_API void ThinGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k,       \
                                float alpha, const float* a, int64_t lda, const float* b,          \
                                int64_t ldb, float beta, float* c, int64_t ldc);                   \
  SSLI_KERNEL_API void ThinGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k,       \
                                double alpha, const double* a, int64_t lda, const double* b,       \
                                int64_t ldb, double beta, double* c, int64_t ldc);                 \
  /* LinearBiasRelu of kernels.h for 1 <= k <= kThinGemmMaxK (thin_gemm.h). */                     \
  SSLI_KERNEL_API void ThinLinearBiasRelu(int64_t m, int64_t n, int64_t k, const float* x,         \
                                          const float* w, const float* bias, float* y);            \
  SSLI_KERNEL_API void ThinLinearBiasRelu(int64_t m, int64_t n, int64_t k, const double* x,        \
                                          const double* w, const double* bias, double* y);         \
  /* dst (rows x cols, dense) = src (rows x cols, leading dimension ld) rounded to bfloat16        \
     bits, to nearest even; NaN stays NaN (bfloat16.cc). */                                        \
  SSLI_KERNEL_API void RoundToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t ld,   \
                                       uint16_t* dst);                                             \
  /* The bfloat16 operand producers of kernels.h (bfloat16.cc). */                                 \
  SSLI_KERNEL_API void RoundRowsToBfloat16(int64_t rows, int64_t cols, const float* src,           \
                                           int64_t lds, uint16_t* dst, int64_t ldd);               \
  SSLI_KERNEL_API void SegmentSumRowsToBfloat16(int64_t rows, int64_t cols, const float* src,      \
                                                int64_t lds, const int32_t* offsets,               \
                                                const int32_t* index, uint16_t* dst, int64_t ldd); \
  SSLI_KERNEL_API void Im2Col1dToBfloat16(int64_t n, int64_t steps, int64_t c, int64_t kernel,     \
                                          int64_t stride, int64_t padding, int64_t out_steps,      \
                                          const float* x, uint16_t* cols);                         \
  }

SSLI_DECLARE_ISA_NAMESPACE(x86_64_v3)
SSLI_DECLARE_ISA_NAMESPACE(x86_64_v4)
