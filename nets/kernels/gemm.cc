// Gemm of kernels.h.
//
// float: products with k <= kThinGemmMaxK go to ThinGemm (thin_gemm.h); the
// rest to oneDNN, which picks its kernels for the CPU at run time:
//  - float32 inputs: dnnl_sgemm. Measured on Zen 5 (docs/kernels.md) it is
//    within 10 % of a matmul primitive made for the exact shape, and needs
//    no primitive: the row counts change with every batch, and creating a
//    primitive costs 0.4-2.8 ms, longer than most products here take.
//  - bfloat16 inputs (CurrentGemmPrecision() kBfloat16: the process's
//    precision or the calling thread's override): the matmul primitive with
//    run-time shapes and strides (one primitive per thread, alpha and beta),
//    on operands rounded to bfloat16, accumulating into the float32 C;
//    GemmBfloat16 takes operands its caller rounded once for several
//    products, Gemm rounds both on each call.
// oneDNN runs on the same OpenMP runtime as the other kernels: on
// NumThreads() threads, or on the calling thread alone inside a parallel
// region (the shards of nets/sharded_step.h), so nothing oversubscribes.
// double (gradient checks) runs Eigen's blocked GEMM, as does float when
// SSLI_GEMM=eigen is in the environment (a reference for benchmarks).
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <list>
#include <map>
#include <mutex>
#include <shared_mutex>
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
std::atomic<int64_t> gemm_thread_ns{0};
std::atomic<int64_t> rounding_thread_ns{0};

// Adds the scope's wall time times its threads to `total` (GemmThreadSeconds).
class ThreadTimeScope {
 public:
  explicit ThreadTimeScope(std::atomic<int64_t>* total)
      : total_(total),
        threads_(omp_in_parallel() ? 1 : omp_get_max_threads()),
        start_(std::chrono::steady_clock::now()) {}
  ~ThreadTimeScope() {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::steady_clock::now() - start_)
                        .count();
    total_->fetch_add(ns * threads_, std::memory_order_relaxed);
  }
  ThreadTimeScope(const ThreadTimeScope&) = delete;
  ThreadTimeScope& operator=(const ThreadTimeScope&) = delete;

 private:
  std::atomic<int64_t>* total_;
  int threads_;
  std::chrono::steady_clock::time_point start_;
};
std::atomic<GemmPrecision> gemm_precision{GemmPrecision::kFloat32};
// Per thread: the shards of nets/sharded_step.h each run their own tape.
thread_local ThreadGemmPrecision thread_precision = ThreadGemmPrecision::kNone;

GemmPrecision EffectivePrecision() {
  switch (thread_precision) {
    case ThreadGemmPrecision::kFloat32:
      return GemmPrecision::kFloat32;
    case ThreadGemmPrecision::kBfloat16:
      return GemmPrecision::kBfloat16;
    case ThreadGemmPrecision::kNone:
      break;
  }
  return gemm_precision.load(std::memory_order_relaxed);
}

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
  const ThreadTimeScope timer(&gemm_thread_ns);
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

// The arrays of HoldBfloat16Copy, each held by `holders` callers (two
// evaluations of one model may run side by side). A product finds its
// operand under the shared lock; its holder keeps the copy alive until
// after its products.
struct HeldCopy {
  const float* begin;
  int64_t count;
  int holders;
  std::vector<uint16_t> bits;
};
std::shared_mutex held_mutex;
std::list<HeldCopy> held_copies;  // guarded by held_mutex; a list keeps bits in place

// HeldBfloat16Copy of kernels.h.
const uint16_t* FindHeldCopy(const float* values, int64_t rows, int64_t cols, int64_t ld) {
  std::shared_lock<std::shared_mutex> lock(held_mutex);
  if (held_copies.empty()) return nullptr;
  const auto address = reinterpret_cast<uintptr_t>(values);
  for (const HeldCopy& held : held_copies) {
    const auto begin = reinterpret_cast<uintptr_t>(held.begin);
    const auto end = reinterpret_cast<uintptr_t>(held.begin + held.count);
    if (address < begin || address >= end) continue;
    const int64_t offset = values - held.begin;
    // The last element read must lie inside the same array.
    if (rows > 0 && cols > 0 && offset + (rows - 1) * ld + cols > held.count) return nullptr;
    return held.bits.data() + offset;
  }
  return nullptr;
}

// C = alpha op(A) op(B) + beta C on bfloat16 operands: each is used as
// given rounded (dense), from a held copy (with its float matrix's leading
// dimension), or rounded here into a dense buffer of the stored layout.
void Bfloat16Gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha,
                  const Bfloat16Operand& a, const Bfloat16Operand& b, float beta, float* c,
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
    // The stored matrices, dense in the same layout.
    const int64_t a_rows = trans_a ? k : m, a_cols = trans_a ? m : k;
    const int64_t b_rows = trans_b ? n : k, b_cols = trans_b ? k : n;
    // The buffers only grow: resize() to a larger size would zero the
    // new part on every call (once ~3 % of a bf16 step in memset).
    // An operand's bf16 bits and their leading dimension: given already
    // rounded (dense), a held copy (the float matrix's ld), else rounded here.
    auto bits_of = [](const Bfloat16Operand& x, int64_t rows, int64_t cols,
                      std::vector<uint16_t>* buffer, int64_t* ld) -> const uint16_t* {
      *ld = cols;
      if (x.rounded != nullptr) return x.rounded;
      if (const uint16_t* held = FindHeldCopy(x.values, rows, cols, x.ld)) {
        *ld = x.ld;
        return held;
      }
      if (buffer->size() < static_cast<size_t>(rows * cols)) buffer->resize(rows * cols);
      RoundToBfloat16(rows, cols, x.values, x.ld, buffer->data());
      return buffer->data();
    };
    int64_t lda = 0, ldb = 0;
    const uint16_t* a_bits = bits_of(a, a_rows, a_cols, &a16, &lda);
    const uint16_t* b_bits = bits_of(b, b_rows, b_cols, &b16, &ldb);
    using dt = dnnl::memory::data_type;
    using dims = dnnl::memory::dims;
    const dnnl::memory::desc a_md({m, k}, dt::bf16, trans_a ? dims{1, lda} : dims{lda, 1});
    const dnnl::memory::desc b_md({k, n}, dt::bf16, trans_b ? dims{1, ldb} : dims{ldb, 1});
    const dnnl::memory::desc c_md({m, n}, dt::f32, dims{ldc, 1});
    // oneDNN only reads the source operands.
    dnnl::memory am(a_md, CpuEngine(), const_cast<uint16_t*>(a_bits)),
        bm(b_md, CpuEngine(), const_cast<uint16_t*>(b_bits)), cm(c_md, CpuEngine(), c);
    const ThreadTimeScope timer(&gemm_thread_ns);
    found->second.execute(stream, {{DNNL_ARG_SRC, am}, {DNNL_ARG_WEIGHTS, bm}, {DNNL_ARG_DST, cm}});
  } catch (const dnnl::error& e) {
    OneDnnFailed("bf16 matmul", e.what());
  }
}

bool RoundsToBfloat16(int64_t k) {
  return k > kThinGemmMaxK && !UseEigenForFloat() &&
         EffectivePrecision() == GemmPrecision::kBfloat16;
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
    if (RoundsToBfloat16(k)) {
      Bfloat16Gemm(trans_a, trans_b, m, n, k, alpha, {a, nullptr, lda}, {b, nullptr, ldb}, beta, c,
                   ldc);
      return;
    }
    if (!UseEigenForFloat()) {
      SgemmGemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
      return;
    }
  }
  const ThreadTimeScope timer(&gemm_thread_ns);
  EigenGemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

template <typename T>
void LinearBiasReluImpl(int64_t rows, int64_t out, int64_t k, const T* x, const T* w, const T* bias,
                        T* y) {
  if (k >= 1 && k <= kThinGemmMaxK) {
    if (rows == 0 || out == 0) return;
    gemm_flops.fetch_add(2 * rows * out * k, std::memory_order_relaxed);
    internal::ThinLinearBiasRelu(rows, out, k, x, w, bias, y);
    return;
  }
  GemmImpl(false, true, rows, out, k, T(1), x, k, w, k, T(0), y, out);
  AddRowVectorRelu(rows, out, y, bias, y);
}

}  // namespace

const char* GemmBackend() { return UseEigenForFloat() ? "eigen" : "onednn"; }

int64_t GemmFlops() { return gemm_flops.load(std::memory_order_relaxed); }
double GemmThreadSeconds() { return 1e-9 * gemm_thread_ns.load(std::memory_order_relaxed); }
double RoundingThreadSeconds() { return 1e-9 * rounding_thread_ns.load(std::memory_order_relaxed); }
void ResetGemmFlops() {
  gemm_flops.store(0, std::memory_order_relaxed);
  gemm_thread_ns.store(0, std::memory_order_relaxed);
  rounding_thread_ns.store(0, std::memory_order_relaxed);
}

void RoundToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t ld, uint16_t* dst) {
  const ThreadTimeScope timer(&rounding_thread_ns);
  internal::RoundToBfloat16(rows, cols, src, ld, dst);
}

void HoldBfloat16Copy(const float* values, int64_t count) {
  std::unique_lock<std::shared_mutex> lock(held_mutex);
  for (HeldCopy& held : held_copies) {
    if (held.begin == values && held.count == count) {
      ++held.holders;  // the values are fixed: the copy stands
      return;
    }
  }
  HeldCopy& held = held_copies.emplace_back(HeldCopy{values, count, 1, {}});
  held.bits.resize(count);
  RoundToBfloat16(1, count, values, count, held.bits.data());
}
void ReleaseBfloat16Copy(const float* values, int64_t count) {
  std::unique_lock<std::shared_mutex> lock(held_mutex);
  for (auto it = held_copies.begin(); it != held_copies.end(); ++it) {
    if (it->begin == values && it->count == count) {
      if (--it->holders == 0) held_copies.erase(it);
      return;
    }
  }
}
const uint16_t* HeldBfloat16Copy(const float* values, int64_t rows, int64_t cols, int64_t ld) {
  return FindHeldCopy(values, rows, cols, ld);
}

void SetGemmPrecision(GemmPrecision precision) { gemm_precision.store(precision); }
GemmPrecision CurrentGemmPrecision() { return EffectivePrecision(); }
ThreadGemmPrecision SetThreadGemmPrecision(ThreadGemmPrecision precision) {
  const ThreadGemmPrecision previous = thread_precision;
  thread_precision = precision;
  return previous;
}

void Gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha, const float* a,
          int64_t lda, const float* b, int64_t ldb, float beta, float* c, int64_t ldc) {
  GemmImpl(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

bool GemmRoundsToBfloat16(int64_t k) { return RoundsToBfloat16(k); }

void GemmBfloat16(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha,
                  const Bfloat16Operand& a, const Bfloat16Operand& b, float beta, float* c,
                  int64_t ldc) {
  if (!RoundsToBfloat16(k)) {
    std::fprintf(stderr, "ssli kernels: GemmBfloat16 with k = %lld outside bf16 precision\n",
                 static_cast<long long>(k));
    std::abort();
  }
  if (m == 0 || n == 0) return;
  gemm_flops.fetch_add(2 * m * n * k, std::memory_order_relaxed);
  Bfloat16Gemm(trans_a, trans_b, m, n, k, alpha, a, b, beta, c, ldc);
}

void Gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, double alpha,
          const double* a, int64_t lda, const double* b, int64_t ldb, double beta, double* c,
          int64_t ldc) {
  GemmImpl(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}

void LinearBiasRelu(int64_t rows, int64_t out, int64_t k, const float* x, const float* w,
                    const float* bias, float* y) {
  LinearBiasReluImpl(rows, out, k, x, w, bias, y);
}
void LinearBiasRelu(int64_t rows, int64_t out, int64_t k, const double* x, const double* w,
                    const double* bias, double* y) {
  LinearBiasReluImpl(rows, out, k, x, w, bias, y);
}

}  // namespace ssli::nets::kernels
