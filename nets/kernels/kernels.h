// Hot numeric kernels of the nets/ tape: the raw-array boundary of the
// ssli_nets_kernels shared library.
//
// The rest of the project is built for baseline x86-64 and must never share
// Eigen objects with code compiled with other SIMD flags (see
// docs/build_stack.md), so only pointers, sizes and flags cross this
// header, and the library hides every other symbol (-fvisibility=hidden).
//
// One binary runs on every x86-64-v3 (AVX2 + FMA) CPU and uses AVX-512
// where the CPU has it (docs/kernels.md):
//  - float products go to oneDNN (dnnl_sgemm, or the matmul primitive for
//    bf16 inputs), which picks its instruction set at run time;
//  - our own kernels (GroupNorm, element-wise, im2col, thin products) are
//    compiled twice, for x86-64-v3 and x86-64-v4 (AVX-512), into two hidden
//    libraries; the first call picks one for the CPU (isa_dispatch.cc).
// SSLI_MAX_CPU_ISA=AVX2 in the environment forces the x86-64-v3 kernels and
// caps oneDNN at AVX2 too (as ONEDNN_MAX_CPU_ISA=AVX2 would), to test the
// AVX2 path on an AVX-512 machine.
//
// All matrices are row-major with an explicit leading dimension (the stride
// between rows, in elements). Every kernel exists for float (training) and
// double (gradient checks). `accumulate` = false overwrites the output,
// true adds to it.
//
//   ssli::nets::kernels::SetNumThreads(2);
//   // C (m x n) = A (m x k) * B^T (B is n x k):
//   ssli::nets::kernels::Gemm(false, true, m, n, k, 1.0f, a, k, b, k, 0.0f, c, n);
#pragma once

#include <cstdint>

#define SSLI_KERNEL_API __attribute__((visibility("default")))

namespace ssli::nets::kernels {

// Threads used by every kernel (OpenMP, oneDNN and Eigen's parallel GEMM,
// which all run on the one OpenMP runtime: a kernel called inside a parallel
// region runs on its calling thread only). >= 1.
SSLI_KERNEL_API void SetNumThreads(int threads);
SSLI_KERNEL_API int NumThreads();
// Floating-point operations (2 m n k per product) of all Gemm calls since
// the last reset: the dominant work of a training step, for benchmarks.
SSLI_KERNEL_API int64_t GemmFlops();
// Where a step's time goes, for benchmarks (docs/kernels.md): seconds spent
// multiplying in the Gemm / GemmBfloat16 calls with k > 4 (oneDNN or
// Eigen, without the bf16 operand rounding), and inside RoundToBfloat16
// (within those calls or outside them), each call's wall time times the
// threads it ran on (1 inside a parallel region), summed over the calling
// threads since the last reset.
SSLI_KERNEL_API double GemmThreadSeconds();
SSLI_KERNEL_API double RoundingThreadSeconds();
// Resets GemmFlops and both timers.
SSLI_KERNEL_API void ResetGemmFlops();
// Where float products go: "onednn" (default) or "eigen" (SSLI_GEMM=eigen in
// the environment, a reference for benchmarks); gemm.cc.
SSLI_KERNEL_API const char* GemmBackend();

// Inputs of the float products with k > 4 (gemm.cc). kBfloat16 rounds both
// operands to bfloat16 (round to nearest even) and accumulates in float32
// into a float32 C: the mixed precision of `--precision=bf16`. Weights,
// gradients and optimiser state stay float32; double products (gradient
// checks) are never affected. SetGemmPrecision sets the process's precision
// (before starting threads); a thread may override it for the products it
// calls (SetThreadGemmPrecision: nets/precision.h's PrecisionScope, and the
// tape running an op's backward in the precision of its forward).
enum class GemmPrecision { kFloat32, kBfloat16 };
SSLI_KERNEL_API void SetGemmPrecision(GemmPrecision precision);
// The precision of this thread's next products: its override if it has
// one, else the process's.
SSLI_KERNEL_API GemmPrecision CurrentGemmPrecision();
// This thread's override of the process precision; kNone = no override.
enum class ThreadGemmPrecision { kNone, kFloat32, kBfloat16 };
// Sets this thread's override and returns the previous one (to restore it).
SSLI_KERNEL_API ThreadGemmPrecision SetThreadGemmPrecision(ThreadGemmPrecision precision);
// A product's operand under GemmPrecision::kBfloat16 (GemmBfloat16): a
// float matrix (`values`, rounded by the product), or the same matrix
// already rounded by RoundToBfloat16 (`rounded`, dense: its leading
// dimension is its stored column count). `ld` is the float matrix's
// leading dimension; `rounded` takes precedence when both are given.
struct Bfloat16Operand {
  const float* values = nullptr;
  const uint16_t* rounded = nullptr;
  int64_t ld = 0;
};
// True when Gemm with inner dimension k rounds its operands to bfloat16
// (CurrentGemmPrecision() kBfloat16, the oneDNN backend, k > 4): then GemmBfloat16
// computes the same product, to the bit. A matrix that feeds several
// products (a weight read by every chunk of a graph convolution, a gathered
// chunk read by the dx and the dW product) is rounded once that way instead
// of once per product.
SSLI_KERNEL_API bool GemmRoundsToBfloat16(int64_t k);
// dst (rows x cols, dense) = src (rows x cols, leading dimension ld) rounded
// to bfloat16 bits, to nearest even; NaN stays NaN.
SSLI_KERNEL_API void RoundToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t ld,
                                     uint16_t* dst);
// Producers of a product's bfloat16 operand: each writes the bits that
// RoundToBfloat16 gives for the float values of its float counterpart,
// without storing the float matrix and reading it again to round it
// (docs/kernels.md). `dst` rows are ldd bfloat16 values apart.
//  - RoundRowsToBfloat16: RoundToBfloat16 into a strided dst;
//  - SegmentSumRowsToBfloat16: SegmentSumRows (not accumulating);
//  - Im2Col1dToBfloat16: Im2Col1d (dense columns).
SSLI_KERNEL_API void RoundRowsToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t lds,
                                         uint16_t* dst, int64_t ldd);
SSLI_KERNEL_API void SegmentSumRowsToBfloat16(int64_t rows, int64_t cols, const float* src,
                                              int64_t lds, const int32_t* offsets,
                                              const int32_t* index, uint16_t* dst, int64_t ldd);
SSLI_KERNEL_API void Im2Col1dToBfloat16(int64_t n, int64_t steps, int64_t c, int64_t kernel,
                                        int64_t stride, int64_t padding, int64_t out_steps,
                                        const float* x, uint16_t* cols);
// Float arrays whose values stay fixed for a while (a trained model's
// weights during an evaluation), rounded to bfloat16 once: every bf16
// product (Gemm, GemmBfloat16) whose operand lies inside a held array reads
// its held copy instead of rounding the operand again (the same bits).
// HoldBfloat16Copy rounds `count` values now (or counts one more holder of
// the same array); they must not change until each holder has called
// ReleaseBfloat16Copy with the same arguments, after its last product.
// Thread-safe.
SSLI_KERNEL_API void HoldBfloat16Copy(const float* values, int64_t count);
SSLI_KERNEL_API void ReleaseBfloat16Copy(const float* values, int64_t count);
// The held copy of the stored rows x cols matrix at `values` (leading
// dimension ld, the same in the copy), or null when no held array holds it.
SSLI_KERNEL_API const uint16_t* HeldBfloat16Copy(const float* values, int64_t rows, int64_t cols,
                                                 int64_t ld);
// C = alpha * op(A) * op(B) + beta * C of Gemm's contract on operands
// rounded to bfloat16 (given rounded, or rounded here), accumulated in
// float32 into the float32 C. Requires GemmRoundsToBfloat16(k). Counts in
// GemmFlops() like Gemm.
SSLI_KERNEL_API void GemmBfloat16(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k,
                                  float alpha, const Bfloat16Operand& a, const Bfloat16Operand& b,
                                  float beta, float* c, int64_t ldc);
// True when the CPU multiplies bfloat16 natively (AVX512_BF16, or AMX) and
// no ISA cap hides it: oneDNN would otherwise emulate it, slower than float32.
SSLI_KERNEL_API bool CpuHasBfloat16();

// The instruction sets in use, e.g. "kernels x86-64-v4 (AVX-512), oneDNN
// 2.6.3 avx512_core_bf16, bf16 native" (isa_dispatch.cc).
SSLI_KERNEL_API const char* IsaDescription();

// Shape of a GroupNorm input: `rows` x `cols` values; a *sample* is
// `rows_per_sample` consecutive rows (1 for an (N, C) input, L for the
// time-major (N*L, C) layout of an (N, C, L) tensor); each sample row is split
// into `groups` equal column groups (then rows_per_sample must be 1). Each
// (sample, group) block is normalised over all its values; gamma and beta
// have one entry per column.
struct GroupNormShape {
  int64_t rows = 0;
  int64_t cols = 0;
  int64_t rows_per_sample = 1;
  int64_t groups = 1;
};

// The kernels compiled once per instruction set (isa_kernels.h declares
// the per-ISA copies with this list).
#define SSLI_DECLARE_ISA_KERNELS(T)                                                                \
  /* y = act(gamma * xhat + beta + residual), xhat = (x - mean) * inv_std per (sample, group),     \
     inv_std = 1 / sqrt(var + eps) (biased variance). residual may be null; act is ReLU when       \
     `relu`. Stores xhat (rows x cols) and inv_std (one per sample and group) for backward;        \
     xhat may alias x, or be null (inference: not stored). */                                      \
  SSLI_KERNEL_API void GroupNormForward(const GroupNormShape& shape, const T* x, const T* gamma,   \
                                        const T* beta, const T* residual, bool relu, T eps,        \
                                        T* xhat, T* inv_std, T* y);                                \
  /* Adjoints of GroupNormForward given dy. dx and dresidual may be null (not needed);             \
     dgamma and dbeta always accumulate. y is only read when `relu`. */                            \
  SSLI_KERNEL_API void GroupNormBackward(const GroupNormShape& shape, const T* dy, const T* y,     \
                                         const T* xhat, const T* inv_std, const T* gamma,          \
                                         bool relu, T* dx, bool accumulate_dx, T* dresidual,       \
                                         bool accumulate_residual, T* dgamma, T* dbeta);           \
  /* y = max(x, 0); NaN -> NaN. */                                                                 \
  SSLI_KERNEL_API void Relu(int64_t n, const T* x, T* y);                                          \
  /* dx (+)= dy where y > 0. */                                                                    \
  SSLI_KERNEL_API void ReluBackward(int64_t n, const T* y, const T* dy, T* dx, bool accumulate);   \
  /* dst (+)= scale * src. */                                                                      \
  SSLI_KERNEL_API void Scale(int64_t n, T scale, const T* src, T* dst, bool accumulate);           \
  /* y = a + b. */                                                                                 \
  SSLI_KERNEL_API void Add(int64_t n, const T* a, const T* b, T* y);                               \
  /* y (rows x cols) = x + b broadcast over rows (b has cols entries). y may alias x. */           \
  SSLI_KERNEL_API void AddRowVector(int64_t rows, int64_t cols, const T* x, const T* b, T* y);     \
  /* y = max(x + b, 0), b broadcast over rows: AddRowVector then Relu in one pass. y may alias     \
     x. */                                                                                         \
  SSLI_KERNEL_API void AddRowVectorRelu(int64_t rows, int64_t cols, const T* x, const T* b, T* y); \
  /* out[c] (+)= sum_r x[r][c]. */                                                                 \
  SSLI_KERNEL_API void ColumnSums(int64_t rows, int64_t cols, const T* x, int64_t ldx, T* out,     \
                                  bool accumulate);                                                \
  /* dst row i (+)= src row index[i], i < n; rows have `cols` values, strides lds / ldd. */        \
  SSLI_KERNEL_API void GatherRows(int64_t n, int64_t cols, const T* src, int64_t lds,              \
                                  const int32_t* index, T* dst, int64_t ldd, bool accumulate);     \
  /* dst row index[i] += src row i, i < n (serial: repeated indices are summed in order). */       \
  SSLI_KERNEL_API void ScatterAddRows(int64_t n, int64_t cols, const T* src, int64_t lds,          \
                                      const int32_t* index, T* dst, int64_t ldd);                  \
  /* Compressed-row sum: dst row r (+)= sum over e in [offsets[r], offsets[r+1]) of src row        \
     index[e], r < rows. Rows are independent, so this runs in parallel; a row with an empty       \
     range gets 0 (or is left unchanged when accumulating). */                                     \
  SSLI_KERNEL_API void SegmentSumRows(int64_t rows, int64_t cols, const T* src, int64_t lds,       \
                                      const int32_t* offsets, const int32_t* index, T* dst,        \
                                      int64_t ldd, bool accumulate);                               \
  /* Conv1d columns in the time-major layout (nets/ops_sequence.h): x is (n*steps, c), cols        \
     (n*out_steps, c*kernel) with column ci*kernel + k of row (s, l) = x[s*steps + l*stride +      \
     k - padding][ci], zero outside the sequence. Col2Im1d adds the columns back (its adjoint). */ \
  SSLI_KERNEL_API void Im2Col1d(int64_t n, int64_t steps, int64_t c, int64_t kernel,               \
                                int64_t stride, int64_t padding, int64_t out_steps, const T* x,    \
                                T* cols);                                                          \
  SSLI_KERNEL_API void Col2Im1d(int64_t n, int64_t steps, int64_t c, int64_t kernel,               \
                                int64_t stride, int64_t padding, int64_t out_steps, const T* cols, \
                                T* dx, bool accumulate);

#define SSLI_DECLARE_KERNELS(T)                                                                   \
  /* C = alpha * op(A) * op(B) + beta * C; op(A) is m x k, op(B) is k x n. beta == 0 never        \
     reads C (it may hold garbage). */                                                            \
  SSLI_KERNEL_API void Gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha, \
                            const T* a, int64_t lda, const T* b, int64_t ldb, T beta, T* c,       \
                            int64_t ldc);                                                         \
  /* y (rows x out, dense) = max(x w^T + bias, 0): x is rows x k, w is out x k, bias has out      \
     entries. The bits of Gemm(false, true, ...) then AddRowVectorRelu; for k <= kThinGemmMaxK    \
     (thin_gemm.h) each row gets its bias and ReLU while it is still in cache. */                 \
  SSLI_KERNEL_API void LinearBiasRelu(int64_t rows, int64_t out, int64_t k, const T* x,           \
                                      const T* w, const T* bias, T* y);                           \
  SSLI_DECLARE_ISA_KERNELS(T)

SSLI_DECLARE_KERNELS(float)
SSLI_DECLARE_KERNELS(double)

#undef SSLI_DECLARE_KERNELS

}  // namespace ssli::nets::kernels
