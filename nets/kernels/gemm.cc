// Gemm of kernels.h.
//
// float: products with k <= kThinGemmMaxK go to ThinGemm (thin_gemm.h); the
// rest to oneDNN, which picks its kernels for the CPU at run time:
//  - float32 inputs: dnnl_sgemm. Measured on Zen 5 (docs/kernels.md) it is
//    within 10 % of a matmul primitive made for the exact shape, and needs
//    no primitive: the row counts change with every batch, and creating a
//    primitive costs 0.4-2.8 ms, longer than most products here take.
//  - bfloat16 inputs (GemmPrecision::kBfloat16): the matmul primitive with
//    run-time shapes and strides (one primitive per thread, alpha and beta),
//    on operands rounded to bfloat16, accumulating into the float32 C.
// oneDNN runs on the same OpenMP runtime as the other kernels: on
// NumThreads() threads, or on the calling thread alone inside a parallel
// region (the shards of nets/sharded_step.h), so nothing oversubscribes.
// double (gradient checks) runs Eigen's blocked GEMM, as does float when
// SSLI_GEMM=eigen is in the environment (a reference for benchmarks).
#include <omp.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <tuple>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <oneapi/dnnl/dnnl.hpp>
#include <oneapi/dnnl/dnnl_debug.h>

#include "nets/kernels/isa_dispatch.h"
#include "nets/kernels/kernels.h"
#include "nets/kernels/thin_gemm.h"

namespace ssli::nets::kernels {
namespace {

// Shard threads call Gemm concurrently (nets/sharded_step.h).
std::atomic<int64_t> gemm_flops{0};
std::atomic<GemmPrecision> gemm_precision{GemmPrecision::kFloat32};

bool UseEigenForFloat() {
  static const bool eigen = [] {
    const char* choice = std::getenv("SSLI_GEMM");
    return choice != nullptr && std::strcmp(choice, "eigen") == 0;
  }();
  return eigen;
}

template <typename T>
using RowMajor = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using ConstView = Eigen::Map<const RowMajor<T>, Eigen::Unaligned, Eigen::OuterStride<>>;
template <typename T>
using View = Eigen::Map<RowMajor<T>, Eigen::Unaligned, Eigen::OuterStride<>>;

template <typename T, typename A, typename B>
void Multiply(T alpha, const A& a, const B& b, T beta, View<T>* c) {
  if (beta == T(0)) {
    c->noalias() = alpha * a * b;
  } else {
    if (beta != T(1)) *c *= beta;
    c->noalias() += alpha * a * b;
  }
}

template <typename T>
void EigenGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha, const T* a,
               int64_t lda, const T* b, int64_t ldb, T beta, T* c, int64_t ldc) {
  View<T> cv(c, m, n, Eigen::OuterStride<>(ldc));
  ConstView<T> av(a, trans_a ? k : m, trans_a ? m : k, Eigen::OuterStride<>(lda));
  ConstView<T> bv(b, trans_b ? n : k, trans_b ? k : n, Eigen::OuterStride<>(ldb));
  if (!trans_a && !trans_b) {
    Multiply(alpha, av, bv, beta, &cv);
  } else if (!trans_a && trans_b) {
    Multiply(alpha, av, bv.transpose(), beta, &cv);
  } else if (trans_a && !trans_b) {
    Multiply(alpha, av.transpose(), bv, beta, &cv);
  } else {
    Multiply(alpha, av.transpose(), bv.transpose(), beta, &cv);
  }
}

[[noreturn]] void OneDnnFailed(const char* what, const char* detail) {
  std::fprintf(stderr, "ssli kernels: oneDNN %s failed: %s\n", what, detail);
  std::abort();
}

void SgemmGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha,
               const float* a, int64_t lda, const float* b, int64_t ldb, float beta, float* c,
               int64_t ldc) {
  // dnnl_sgemm is row-major, like kernels.h.
  const dnnl_status_t status = dnnl_sgemm(trans_a ? 'T' : 'N', trans_b ? 'T' : 'N', m, n, k, alpha,
                                          a, lda, b, ldb, beta, c, ldc);
  if (status != dnnl_success) OneDnnFailed("sgemm", dnnl_status2str(status));
}

const dnnl::engine& CpuEngine() {
  static const dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  return engine;
}

// A bf16 x bf16 -> f32 matmul whose shapes and leading dimensions are given
// at each execution. Which stride is 1 (the transposes), alpha and beta are
// fixed at creation (oneDNN 2.6 has no run-time sum scale; with both strides
// left to run time it falls back to its reference kernel), and so is the
// thread count.
dnnl::matmul MakeBfloat16Matmul(bool trans_a, bool trans_b, float alpha, float beta) {
  using dt = dnnl::memory::data_type;
  const dnnl::memory::dim any = DNNL_RUNTIME_DIM_VAL;
  const dnnl::memory::dims dims = {any, any}, rows = {any, 1}, columns = {1, any};
  dnnl::primitive_attr attr;
  if (alpha != 1.0f) attr.set_output_scales(0, {alpha});
  if (beta != 0.0f) {  // beta == 0 must never read C
    dnnl::post_ops sum;
    sum.append_sum(beta);
    attr.set_post_ops(sum);
  }
  const dnnl::matmul::desc desc(dnnl::memory::desc(dims, dt::bf16, trans_a ? columns : rows),
                                dnnl::memory::desc(dims, dt::bf16, trans_b ? columns : rows),
                                dnnl::memory::desc(dims, dt::f32, rows));
  return dnnl::matmul(dnnl::matmul::primitive_desc(desc, attr, CpuEngine()));
}

void Bfloat16Gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha,
                  const float* a, int64_t lda, const float* b, int64_t ldb, float beta, float* c,
                  int64_t ldc) {
  // Each thread keeps its own primitives, stream and rounded operands.
  const int threads = omp_in_parallel() ? 1 : omp_get_max_threads();
  thread_local std::map<std::tuple<bool, bool, float, float, int>, dnnl::matmul> primitives;
  thread_local std::vector<uint16_t> a16, b16;
  try {
    const auto key = std::make_tuple(trans_a, trans_b, alpha, beta, threads);
    auto found = primitives.find(key);
    if (found == primitives.end()) {
      found = primitives.emplace(key, MakeBfloat16Matmul(trans_a, trans_b, alpha, beta)).first;
    }
    thread_local dnnl::stream stream(CpuEngine());
    // The stored matrices, rounded into dense buffers of the same layout.
    const int64_t a_rows = trans_a ? k : m, a_cols = trans_a ? m : k;
    const int64_t b_rows = trans_b ? n : k, b_cols = trans_b ? k : n;
    a16.resize(static_cast<size_t>(a_rows * a_cols));
    b16.resize(static_cast<size_t>(b_rows * b_cols));
    internal::RoundToBfloat16(a_rows, a_cols, a, lda, a16.data());
    internal::RoundToBfloat16(b_rows, b_cols, b, ldb, b16.data());
    using dt = dnnl::memory::data_type;
    using dims = dnnl::memory::dims;
    const dnnl::memory::desc a_md({m, k}, dt::bf16, trans_a ? dims{1, m} : dims{k, 1});
    const dnnl::memory::desc b_md({k, n}, dt::bf16, trans_b ? dims{1, k} : dims{n, 1});
    const dnnl::memory::desc c_md({m, n}, dt::f32, dims{ldc, 1});
    dnnl::memory am(a_md, CpuEngine(), a16.data()), bm(b_md, CpuEngine(), b16.data()),
        cm(c_md, CpuEngine(), c);
    found->second.execute(stream, {{DNNL_ARG_SRC, am}, {DNNL_ARG_WEIGHTS, bm}, {DNNL_ARG_DST, cm}});
  } catch (const dnnl::error& e) {
    OneDnnFailed("bf16 matmul", e.what());
  }
}

template <typename T>
void GemmImpl(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha, const T* a,
              int64_t lda, const T* b, int64_t ldb, T beta, T* c, int64_t ldc) {
  if (m == 0 || n == 0) return;
  gemm_flops.fetch_add(2 * m * n * k, std::memory_order_relaxed);
  if (k == 0) {
    View<T> cv(c, m, n, Eigen::OuterStride<>(ldc));
    if (beta == T(0)) {
      cv.setZero();
    } else {
      cv *= beta;
    }
    return;
  }
  if (k <= kThinGemmMaxK) {
    internal::ThinGemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
    return;
  }
  if constexpr (std::is_same_v<T, float>) {
    if (!UseEigenForFloat()) {
      if (gemm_precision.load(std::memory_order_relaxed) == GemmPrecision::kBfloat16) {
        Bfloat16Gemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
      } else {
        SgemmGemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
      }
      return;
    }
  }
  EigenGemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

}  // namespace

const char* GemmBackend() { return UseEigenForFloat() ? "eigen" : "onednn"; }

int64_t GemmFlops() { return gemm_flops.load(std::memory_order_relaxed); }
void ResetGemmFlops() { gemm_flops.store(0, std::memory_order_relaxed); }

void SetGemmPrecision(GemmPrecision precision) { gemm_precision.store(precision); }
GemmPrecision CurrentGemmPrecision() { return gemm_precision.load(); }

void Gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha, const float* a,
          int64_t lda, const float* b, int64_t ldb, float beta, float* c, int64_t ldc) {
  GemmImpl(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

void Gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, double alpha,
          const double* a, int64_t lda, const double* b, int64_t ldb, double beta, double* c,
          int64_t ldc) {
  GemmImpl(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

}  // namespace ssli::nets::kernels
