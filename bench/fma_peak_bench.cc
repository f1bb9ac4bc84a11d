// The machine's float32 FMA peak per core: the ceiling every GEMM rate in
// bench/README.md is compared with, and the bound behind the speed goals
// (a step of G GFLOP cannot take less than G / (cores * peak) seconds).
//
//   build/bench/fma_peak_bench [--seconds=1]
//
// Twelve independent chains of 8-wide (AVX2) or 16-wide (AVX-512) fused
// multiply-adds, enough to cover the FMA latency on two pipes; one thread,
// then one per core at once. Prints `fma_peak isa=... threads=N gflop_per_s=X`.
// The function carries its own target attribute, so this file needs no
// -march flag (the rest of bench/ is baseline x86-64, docs/build_stack.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr int kChains = 12;

// FLOPs done in `iterations` rounds of kChains fused multiply-adds on
// vectors of `Width` floats; `sink` keeps the result alive. Always inlined
// into the target-specific wrappers below, so its code is generated for
// their instruction set (GCC vector extensions; __builtin_fma per lane
// would not vectorise, so the product-plus-sum is contracted by the wrapper's
// -ffp-contract=fast).
typedef float Float8 __attribute__((vector_size(32)));
typedef float Float16 __attribute__((vector_size(64)));

template <typename Vector, int Width>
[[gnu::always_inline]] inline double FmaChains(long iterations, float* sink) {
  Vector acc[kChains];
  for (int i = 0; i < kChains; ++i)
    for (int l = 0; l < Width; ++l) acc[i][l] = 1.0f + 1e-7f * i;
  Vector scale, shift;
  for (int l = 0; l < Width; ++l) {
    scale[l] = 0.9999999f;
    shift[l] = 1e-8f;
  }
  for (long n = 0; n < iterations; ++n)
    for (int i = 0; i < kChains; ++i) acc[i] = acc[i] * scale + shift;
  float sum = 0;
  for (int i = 0; i < kChains; ++i) sum += acc[i][0];
  *sink = sum;
  return 2.0 * Width * kChains * iterations;
}

__attribute__((target("avx2,fma"), optimize("fp-contract=fast"))) double Avx2Chains(long iterations,
                                                                                    float* sink) {
  return FmaChains<Float8, 8>(iterations, sink);
}

__attribute__((target("avx512f"), optimize("fp-contract=fast"))) double Avx512Chains(
    long iterations, float* sink) {
  return FmaChains<Float16, 16>(iterations, sink);
}

using Chains = double (*)(long, float*);

// GFLOP/s of `threads` threads running `chains` for about `seconds` each.
double Rate(Chains chains, int threads, double seconds) {
  float sink = 0;
  long iterations = 1 << 20;
  // Calibrate on one thread to about a tenth of the requested time.
  for (;;) {
    const auto start = std::chrono::steady_clock::now();
    chains(iterations, &sink);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (took > seconds / 10) {
      iterations = static_cast<long>(iterations * seconds / took);
      break;
    }
    iterations *= 4;
  }
  std::vector<double> flops(threads);
  std::vector<float> sinks(threads);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] { flops[t] = chains(iterations, &sinks[t]); });
  for (std::thread& t : pool) t.join();
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double total = 0;
  for (double f : flops) total += f;
  // The sums are printed only in the impossible case, but their use keeps
  // the compiler from dropping the chains.
  if (sink + sinks[0] == 12345.0f) std::printf("sums %g %g\n", sink, sinks[0]);
  return total / took / 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 1.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--seconds=", 10) == 0) {
      seconds = std::atof(argv[i] + 10);
    } else {
      std::fprintf(stderr,
                   "fma_peak_bench: unknown flag %s (usage: fma_peak_bench [--seconds=S])\n",
                   argv[i]);
      return 2;
    }
  }
  __builtin_cpu_init();
  const bool avx512 = __builtin_cpu_supports("avx512f");
  if (!avx512 && !(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))) {
    std::fprintf(stderr, "fma_peak_bench: this CPU has neither AVX-512F nor AVX2+FMA\n");
    return 1;
  }
  const Chains chains = avx512 ? Avx512Chains : Avx2Chains;
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  for (int threads : {1, cores}) {
    std::printf("fma_peak isa=%s threads=%d gflop_per_s=%.1f\n", avx512 ? "avx512f" : "avx2+fma",
                threads, Rate(chains, threads, seconds));
    if (cores <= 1) break;
  }
  return 0;
}
