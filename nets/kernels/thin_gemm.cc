// ThinGemm of thin_gemm.h, one copy per instruction set (isa_kernels.h).
#include "nets/kernels/thin_gemm.h"

#include <cstddef>
#include <vector>

#include "nets/kernels/isa_kernels.h"
#include "nets/kernels/parallel_loops.h"

namespace ssli::nets::kernels::SSLI_KERNEL_ISA {
namespace {

// c[j] = beta * c[j] + sum_p s[p] * bp[p * n + j] for one output row, with
// K known at compile time so the p loop unrolls and each c[j] is stored once
// (beta == 0 never reads c).
template <typename T, int K>
void Row(int64_t n, const T* s, const T* bp, T beta, T* c) {
  for (int64_t j = 0; j < n; ++j) {
    T sum = s[0] * bp[j];
    for (int p = 1; p < K; ++p) sum += s[p] * bp[p * n + j];
    c[j] = beta == T(0) ? sum : beta * c[j] + sum;
  }
}

// With bias_relu (alpha 1, beta 0: LinearBiasRelu), each row then gets its
// bias and ReLU (as AddRowVectorRelu: v = c + b, v <= 0 ? 0 : v) while it is
// in cache. The row is stored before that loop reads it back, so the sums
// cannot be contracted with the bias: the bits of the two passes.
template <typename T, int K>
void Rows(bool trans_a, int64_t m, int64_t n, T alpha, const T* a, int64_t lda, const T* bp, T beta,
          T* c, int64_t ldc, const T* bias_relu) {
  // Rows are independent: split over the kernel threads when called outside
  // a parallel region (as Eigen's GEMM would be), else one thread per call.
  const bool parallel = m * n >= 65536 && internal::Parallel(m * n);
  internal::ForEach(parallel, m, [&](int64_t i) {
    T s[K];
    for (int p = 0; p < K; ++p) s[p] = alpha * (trans_a ? a[p * lda + i] : a[i * lda + p]);
    T* ci = c + i * ldc;
    Row<T, K>(n, s, bp, beta, ci);
    if (bias_relu == nullptr) return;
#pragma omp simd
    for (int64_t j = 0; j < n; ++j) {
      const T v = ci[j] + bias_relu[j];
      ci[j] = v <= T(0) ? T(0) : v;  // NaN stays NaN
    }
  });
}

template <typename T>
void ThinGemmImpl(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha, const T* a,
                  int64_t lda, const T* b, int64_t ldb, T beta, T* c, int64_t ldc,
                  const T* bias_relu = nullptr) {
  // op(B) as a contiguous k x n block: bp[p * n + j] = op(B)_pj.
  thread_local std::vector<T> packed;
  packed.resize(static_cast<size_t>(k * n));
  T* bp = packed.data();
  for (int64_t p = 0; p < k; ++p)
    for (int64_t j = 0; j < n; ++j) bp[p * n + j] = trans_b ? b[j * ldb + p] : b[p * ldb + j];
  static_assert(kThinGemmMaxK == 4, "one case per k below");
  switch (k) {
    case 1:
      return Rows<T, 1>(trans_a, m, n, alpha, a, lda, bp, beta, c, ldc, bias_relu);
    case 2:
      return Rows<T, 2>(trans_a, m, n, alpha, a, lda, bp, beta, c, ldc, bias_relu);
    case 3:
      return Rows<T, 3>(trans_a, m, n, alpha, a, lda, bp, beta, c, ldc, bias_relu);
    case 4:
      return Rows<T, 4>(trans_a, m, n, alpha, a, lda, bp, beta, c, ldc, bias_relu);
  }
}

// y = max(x w^T + bias, 0) for x m x k, w n x k (LinearBiasRelu's thin case).
template <typename T>
void ThinLinearBiasReluImpl(int64_t m, int64_t n, int64_t k, const T* x, const T* w, const T* bias,
                            T* y) {
  ThinGemmImpl(false, true, m, n, k, T(1), x, k, w, k, T(0), y, n, bias);
}

}  // namespace

void ThinLinearBiasRelu(int64_t m, int64_t n, int64_t k, const float* x, const float* w,
                        const float* bias, float* y) {
  ThinLinearBiasReluImpl(m, n, k, x, w, bias, y);
}
void ThinLinearBiasRelu(int64_t m, int64_t n, int64_t k, const double* x, const double* w,
                        const double* bias, double* y) {
  ThinLinearBiasReluImpl(m, n, k, x, w, bias, y);
}

void ThinGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha,
              const float* a, int64_t lda, const float* b, int64_t ldb, float beta, float* c,
              int64_t ldc) {
  ThinGemmImpl(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

void ThinGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, double alpha,
              const double* a, int64_t lda, const double* b, int64_t ldb, double beta, double* c,
              int64_t ldc) {
  ThinGemmImpl(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

}  // namespace ssli::nets::kernels::SSLI_KERNEL_ISA
