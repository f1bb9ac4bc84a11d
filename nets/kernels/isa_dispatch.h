// Which instruction set the kernels run, internal to the kernels library
// (isa_dispatch.cc): kernels.h's ISA kernels forward to the x86-64-v4 copy
// (AVX-512) when the CPU has it and SSLI_MAX_CPU_ISA does not cap it, else
// to the x86-64-v3 copy (isa_kernels.h).
#pragma once

#include <cstdint>

namespace ssli::nets::kernels::internal {

// True when the x86-64-v4 kernels run. Decided once per process.
bool UseX86_64_v4();

// The per-ISA kernels that only gemm.cc calls (isa_kernels.h).
void ThinGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha,
              const float* a, int64_t lda, const float* b, int64_t ldb, float beta, float* c,
              int64_t ldc);
void ThinGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, double alpha,
              const double* a, int64_t lda, const double* b, int64_t ldb, double beta, double* c,
              int64_t ldc);
void ThinLinearBiasRelu(int64_t m, int64_t n, int64_t k, const float* x, const float* w,
                        const float* bias, float* y);
void ThinLinearBiasRelu(int64_t m, int64_t n, int64_t k, const double* x, const double* w,
                        const double* bias, double* y);
void RoundToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t ld, uint16_t* dst);

}  // namespace ssli::nets::kernels::internal
