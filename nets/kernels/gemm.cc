// Gemm of kernels.h. float products go to OpenBLAS when it is available
// and free to pick its own kernels (about 1.3x Eigen's AVX-512 GEMM on the
// 128-wide products here), single-threaded: parallelism comes from the
// caller (shards) or, when NumThreads() > 1 outside a parallel region, from
// Eigen's OpenMP GEMM instead. Everything else runs Eigen's blocked GEMM,
// except products with a tiny inner dimension (k <= 4, thin_gemm.h), which
// neither BLAS handles well.
//
// OpenBLAS is loaded at run time (dlopen "libopenblas.so.0", Debian's
// libopenblas0-pthread): no build dependency, and Eigen when it is absent.
// It is loaded once, when this library is (before any thread exists), with
// its own CPU detection: an OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE in the
// environment (the Zen 4 machine of bench/README.md pinned Haswell for other
// programs' BLAS, which made OpenBLAS slower than Eigen there: ~110 vs ~150
// GFLOP/s, against ~190 for the AVX-512 kernels it detects) is hidden while it loads
// and restored right after. SSLI_BLAS=eigen forces Eigen; SSLI_BLAS=openblas-pinned
// loads OpenBLAS with the environment's pin; SSLI_BLAS=openblas = default.
#include <dlfcn.h>
#include <omp.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "nets/kernels/kernels.h"
#include "nets/kernels/thin_gemm.h"

namespace ssli::nets::kernels {
namespace {

// Shard threads call Gemm concurrently (nets/sharded_step.h).
std::atomic<int64_t> gemm_flops{0};

template <typename T>
using RowMajor = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using ConstView = Eigen::Map<const RowMajor<T>, Eigen::Unaligned, Eigen::OuterStride<>>;
template <typename T>
using View = Eigen::Map<RowMajor<T>, Eigen::Unaligned, Eigen::OuterStride<>>;

using SgemmFn = void (*)(const char*, const char*, const int*, const int*, const int*,
                        const float*, const float*, const int*, const float*, const int*,
                        const float*, float*, const int*);

struct OpenBlas {
  SgemmFn sgemm = nullptr;
};

// dlopen with the environment variables `names` hidden (the process is
// single-threaded when this runs, see PreloadOpenBlas).
void* OpenWithoutEnv(const char* library, std::initializer_list<const char*> names) {
  std::vector<std::pair<const char*, std::string>> saved;
  for (const char* name : names) {
    if (const char* value = std::getenv(name)) {
      saved.emplace_back(name, value);
      unsetenv(name);
    }
  }
  void* handle = dlopen(library, RTLD_NOW | RTLD_LOCAL);
  for (const auto& [name, value] : saved) setenv(name, value.c_str(), /*overwrite=*/1);
  return handle;
}

const OpenBlas& LoadOpenBlas() {
  static const OpenBlas blas = [] {
    OpenBlas b;
    const char* choice = std::getenv("SSLI_BLAS");
    if (choice != nullptr && std::strcmp(choice, "eigen") == 0) return b;
    const bool pinned = choice != nullptr && std::strcmp(choice, "openblas-pinned") == 0;
    void* handle = pinned ? dlopen("libopenblas.so.0", RTLD_NOW | RTLD_LOCAL)
                          : OpenWithoutEnv("libopenblas.so.0",
                                           {"OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE"});
    if (handle == nullptr) return b;
    auto set_threads = reinterpret_cast<void (*)(int)>(dlsym(handle, "openblas_set_num_threads"));
    if (set_threads != nullptr) set_threads(1);
    b.sgemm = reinterpret_cast<SgemmFn>(dlsym(handle, "sgemm_"));
    return b;
  }();
  return blas;
}

// Loads OpenBLAS when this library is loaded: the environment may only be
// changed while no other thread can read it.
__attribute__((constructor)) void PreloadOpenBlas() { LoadOpenBlas(); }

// Row-major C = op(A) op(B) is column-major C^T = op(B)^T op(A)^T.
bool OpenBlasGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha,
                  const float* a, int64_t lda, const float* b, int64_t ldb, float beta, float* c,
                  int64_t ldc) {
  const OpenBlas& blas = LoadOpenBlas();
  if (blas.sgemm == nullptr) return false;
  // Eigen's OpenMP GEMM parallelises when threads are free; OpenBLAS runs on one.
  if (omp_get_max_threads() > 1 && !omp_in_parallel()) return false;
  const int im = static_cast<int>(m), in = static_cast<int>(n), ik = static_cast<int>(k);
  const int ilda = static_cast<int>(lda), ildb = static_cast<int>(ldb), ildc = static_cast<int>(ldc);
  blas.sgemm(trans_b ? "T" : "N", trans_a ? "T" : "N", &in, &im, &ik, &alpha, b, &ildb, a, &ilda,
             &beta, c, &ildc);
  return true;
}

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
void GemmImpl(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha, const T* a,
              int64_t lda, const T* b, int64_t ldb, T beta, T* c, int64_t ldc) {
  if (m == 0 || n == 0) return;
  gemm_flops.fetch_add(2 * m * n * k, std::memory_order_relaxed);
  View<T> cv(c, m, n, Eigen::OuterStride<>(ldc));
  if (k == 0) {
    if (beta == T(0)) {
      cv.setZero();
    } else {
      cv *= beta;
    }
    return;
  }
  if (k <= kThinGemmMaxK) {
    ThinGemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
    return;
  }
  if constexpr (std::is_same_v<T, float>) {
    if (OpenBlasGemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc)) return;
  }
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

}  // namespace

const char* GemmBackend() { return LoadOpenBlas().sgemm ? "openblas+eigen" : "eigen"; }

int64_t GemmFlops() { return gemm_flops.load(std::memory_order_relaxed); }
void ResetGemmFlops() { gemm_flops.store(0, std::memory_order_relaxed); }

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
