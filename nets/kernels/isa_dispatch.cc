// Run-time choice of the instruction set (isa_dispatch.h), the forwarding
// of kernels.h's ISA kernels to it, and IsaDescription / CpuHasBfloat16.
//
// SSLI_MAX_CPU_ISA (environment): AVX2 runs the x86-64-v3 kernels and caps
// oneDNN at AVX2 (unless ONEDNN_MAX_CPU_ISA sets oneDNN's cap itself);
// AVX512 or unset: the best the CPU has. Anything else is refused at start.
#include "nets/kernels/isa_dispatch.h"

#include <strings.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <oneapi/dnnl/dnnl.h>

#include "nets/kernels/isa_kernels.h"
#include "nets/kernels/kernels.h"

namespace ssli::nets::kernels {
namespace {

bool CappedAtAvx2() {
  const char* cap = std::getenv("SSLI_MAX_CPU_ISA");
  return cap != nullptr && strcasecmp(cap, "AVX2") == 0;
}

// Runs when the library loads, before main and before any oneDNN call (its
// ISA cap can only be set then). Compiled for baseline x86-64 so that it can
// report a CPU this library cannot run on instead of dying of SIGILL.
__attribute__((constructor, target("arch=x86-64"))) void CheckCpuAndApplyIsaCap() {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    std::fprintf(stderr,
                 "ssli: this CPU lacks AVX2 or FMA; the nets kernels need x86-64-v3 (Haswell, "
                 "Zen 1 or newer)\n");
    std::_Exit(2);
  }
  const char* cap = std::getenv("SSLI_MAX_CPU_ISA");
  if (cap != nullptr && *cap != '\0' && strcasecmp(cap, "AVX2") != 0 &&
      strcasecmp(cap, "AVX512") != 0) {
    std::fprintf(stderr, "ssli: SSLI_MAX_CPU_ISA=%s: expected AVX2 or AVX512\n", cap);
    std::_Exit(2);
  }
  if (CappedAtAvx2() && std::getenv("ONEDNN_MAX_CPU_ISA") == nullptr &&
      std::getenv("DNNL_MAX_CPU_ISA") == nullptr) {
    dnnl_set_max_cpu_isa(dnnl_cpu_isa_avx2);
  }
}

const char* OneDnnIsaName(dnnl_cpu_isa_t isa) {
  switch (isa) {
    case dnnl_cpu_isa_sse41:
      return "sse41";
    case dnnl_cpu_isa_avx:
      return "avx";
    case dnnl_cpu_isa_avx2:
      return "avx2";
    case dnnl_cpu_isa_avx2_vnni:
      return "avx2_vnni";
    case dnnl_cpu_isa_avx512_mic:
      return "avx512_mic";
    case dnnl_cpu_isa_avx512_mic_4ops:
      return "avx512_mic_4ops";
    case dnnl_cpu_isa_avx512_core:
      return "avx512_core";
    case dnnl_cpu_isa_avx512_core_vnni:
      return "avx512_core_vnni";
    case dnnl_cpu_isa_avx512_core_bf16:
      return "avx512_core_bf16";
    case dnnl_cpu_isa_avx512_core_amx:
      return "avx512_core_amx";
    default:
      return "unknown";
  }
}

}  // namespace

namespace internal {

bool UseX86_64_v4() {
  static const bool use = [] {
    __builtin_cpu_init();
    // The AVX-512 subsets -march=x86-64-v4 may emit; libgcc also checks
    // that the OS saves the zmm registers.
    const bool cpu = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                     __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                     __builtin_cpu_supports("avx512vl");
    return cpu && !CappedAtAvx2();
  }();
  return use;
}

}  // namespace internal

// oneDNN's isa bits are cumulative: avx512_core_amx contains avx512_core_bf16.
bool CpuHasBfloat16() {
  const unsigned isa = dnnl_get_effective_cpu_isa();
  return (isa & dnnl_cpu_isa_avx512_core_bf16) == dnnl_cpu_isa_avx512_core_bf16;
}

const char* IsaDescription() {
  static const std::string description = [] {
    const dnnl_version_t* v = dnnl_version();
    return std::string("kernels ") +
           (internal::UseX86_64_v4() ? "x86-64-v4 (AVX-512)" : "x86-64-v3 (AVX2)") + ", oneDNN " +
           std::to_string(v->major) + "." + std::to_string(v->minor) + "." +
           std::to_string(v->patch) + " " + OneDnnIsaName(dnnl_get_effective_cpu_isa()) +
           ", bf16 " + (CpuHasBfloat16() ? "native" : "none") +
           (CappedAtAvx2() ? ", SSLI_MAX_CPU_ISA=AVX2" : "");
  }();
  return description.c_str();
}

// Forwarding: one predictable branch per call.
#define SSLI_ISA_CALL(name, ...) \
  (internal::UseX86_64_v4() ? x86_64_v4::name(__VA_ARGS__) : x86_64_v3::name(__VA_ARGS__))

namespace internal {

void ThinGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha,
              const float* a, int64_t lda, const float* b, int64_t ldb, float beta, float* c,
              int64_t ldc) {
  SSLI_ISA_CALL(ThinGemm, trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}
void ThinGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, double alpha,
              const double* a, int64_t lda, const double* b, int64_t ldb, double beta, double* c,
              int64_t ldc) {
  SSLI_ISA_CALL(ThinGemm, trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
}
void ThinLinearBiasRelu(int64_t m, int64_t n, int64_t k, const float* x, const float* w,
                        const float* bias, float* y) {
  SSLI_ISA_CALL(ThinLinearBiasRelu, m, n, k, x, w, bias, y);
}
void ThinLinearBiasRelu(int64_t m, int64_t n, int64_t k, const double* x, const double* w,
                        const double* bias, double* y) {
  SSLI_ISA_CALL(ThinLinearBiasRelu, m, n, k, x, w, bias, y);
}
void RoundToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t ld, uint16_t* dst) {
  SSLI_ISA_CALL(RoundToBfloat16, rows, cols, src, ld, dst);
}

}  // namespace internal

void RoundRowsToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t lds, uint16_t* dst,
                         int64_t ldd) {
  SSLI_ISA_CALL(RoundRowsToBfloat16, rows, cols, src, lds, dst, ldd);
}
void SegmentSumRowsToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t lds,
                              const int32_t* offsets, const int32_t* index, uint16_t* dst,
                              int64_t ldd) {
  SSLI_ISA_CALL(SegmentSumRowsToBfloat16, rows, cols, src, lds, offsets, index, dst, ldd);
}
void Im2Col1dToBfloat16(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,
                        int64_t padding, int64_t out_steps, const float* x, uint16_t* cols) {
  SSLI_ISA_CALL(Im2Col1dToBfloat16, n, steps, c, kernel, stride, padding, out_steps, x, cols);
}

#define SSLI_DEFINE_ISA_FORWARDING(T)                                                              \
  void GroupNormForward(const GroupNormShape& shape, const T* x, const T* gamma, const T* beta,    \
                        const T* residual, bool relu, T eps, T* xhat, T* inv_std, T* y) {          \
    SSLI_ISA_CALL(GroupNormForward, shape, x, gamma, beta, residual, relu, eps, xhat, inv_std, y); \
  }                                                                                                \
  void GroupNormBackward(const GroupNormShape& shape, const T* dy, const T* y, const T* xhat,      \
                         const T* inv_std, const T* gamma, bool relu, T* dx, bool accumulate_dx,   \
                         T* dresidual, bool accumulate_residual, T* dgamma, T* dbeta) {            \
    SSLI_ISA_CALL(GroupNormBackward, shape, dy, y, xhat, inv_std, gamma, relu, dx, accumulate_dx,  \
                  dresidual, accumulate_residual, dgamma, dbeta);                                  \
  }                                                                                                \
  void Relu(int64_t n, const T* x, T* y) { SSLI_ISA_CALL(Relu, n, x, y); }                         \
  void ReluBackward(int64_t n, const T* y, const T* dy, T* dx, bool accumulate) {                  \
    SSLI_ISA_CALL(ReluBackward, n, y, dy, dx, accumulate);                                         \
  }                                                                                                \
  void Scale(int64_t n, T scale, const T* src, T* dst, bool accumulate) {                          \
    SSLI_ISA_CALL(Scale, n, scale, src, dst, accumulate);                                          \
  }                                                                                                \
  void Add(int64_t n, const T* a, const T* b, T* y) { SSLI_ISA_CALL(Add, n, a, b, y); }            \
  void AddRowVector(int64_t rows, int64_t cols, const T* x, const T* b, T* y) {                    \
    SSLI_ISA_CALL(AddRowVector, rows, cols, x, b, y);                                              \
  }                                                                                                \
  void AddRowVectorRelu(int64_t rows, int64_t cols, const T* x, const T* b, T* y) {                \
    SSLI_ISA_CALL(AddRowVectorRelu, rows, cols, x, b, y);                                          \
  }                                                                                                \
  void ColumnSums(int64_t rows, int64_t cols, const T* x, int64_t ldx, T* out, bool accumulate) {  \
    SSLI_ISA_CALL(ColumnSums, rows, cols, x, ldx, out, accumulate);                                \
  }                                                                                                \
  void GatherRows(int64_t n, int64_t cols, const T* src, int64_t lds, const int32_t* index,        \
                  T* dst, int64_t ldd, bool accumulate) {                                          \
    SSLI_ISA_CALL(GatherRows, n, cols, src, lds, index, dst, ldd, accumulate);                     \
  }                                                                                                \
  void ScatterAddRows(int64_t n, int64_t cols, const T* src, int64_t lds, const int32_t* index,    \
                      T* dst, int64_t ldd) {                                                       \
    SSLI_ISA_CALL(ScatterAddRows, n, cols, src, lds, index, dst, ldd);                             \
  }                                                                                                \
  void SegmentSumRows(int64_t rows, int64_t cols, const T* src, int64_t lds,                       \
                      const int32_t* offsets, const int32_t* index, T* dst, int64_t ldd,           \
                      bool accumulate) {                                                           \
    SSLI_ISA_CALL(SegmentSumRows, rows, cols, src, lds, offsets, index, dst, ldd, accumulate);     \
  }                                                                                                \
  void Im2Col1d(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,               \
                int64_t padding, int64_t out_steps, const T* x, T* cols) {                         \
    SSLI_ISA_CALL(Im2Col1d, n, steps, c, kernel, stride, padding, out_steps, x, cols);             \
  }                                                                                                \
  void Col2Im1d(int64_t n, int64_t steps, int64_t c, int64_t kernel, int64_t stride,               \
                int64_t padding, int64_t out_steps, const T* cols, T* dx, bool accumulate) {       \
    SSLI_ISA_CALL(Col2Im1d, n, steps, c, kernel, stride, padding, out_steps, cols, dx,             \
                  accumulate);                                                                     \
  }

SSLI_DEFINE_ISA_FORWARDING(float)
SSLI_DEFINE_ISA_FORWARDING(double)

}  // namespace ssli::nets::kernels
