// Speed of the network's own float kernels between the products (nets/kernels/kernels.h),
// one thread, on the shapes an evaluation of the paper model gives them
// (docs/kernels.md, "Where an evaluation's time goes"):
//
//   build/bench/nets_kernels_bench                       # items/s = rows/s
//   build/bench/nets_kernels_bench --benchmark_filter=GroupNorm
//
// The kernels library is a shared library, so the same binary times another
// build's kernels with LD_LIBRARY_PATH=<that build>/nets/kernels (an A/B of a
// kernel change with everything else equal).
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "nets/kernels/kernels.h"

namespace ssli::nets {
namespace {

std::vector<float> RandomValues(int64_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(-2.0f, 2.0f);
  std::vector<float> v(n);
  for (float& e : v) e = uniform(rng);
  return v;
}

// GroupNormForward as inference runs it (no xhat): Args = rows, cols,
// rows_per_sample, residual (0/1). 128 channels per row is the paper
// model's width (lane nodes, actors); 32 x 20 steps its first actor blocks.
void BM_GroupNormForward(benchmark::State& state) {
  kernels::SetNumThreads(1);
  kernels::GroupNormShape shape;
  shape.rows = state.range(0);
  shape.cols = state.range(1);
  shape.rows_per_sample = state.range(2);
  const bool residual = state.range(3) != 0;
  const int64_t n = shape.rows * shape.cols;
  const std::vector<float> x = RandomValues(n, 1), gamma = RandomValues(shape.cols, 2),
                           beta = RandomValues(shape.cols, 3), res = RandomValues(n, 4);
  std::vector<float> y(n), inv_std(shape.rows / shape.rows_per_sample);
  for (auto _ : state) {
    kernels::GroupNormForward(shape, x.data(), gamma.data(), beta.data(),
                              residual ? res.data() : nullptr, /*relu=*/true, 1e-5f, nullptr,
                              inv_std.data(), y.data());
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * shape.rows);
  state.SetLabel(kernels::IsaDescription());
}
BENCHMARK(BM_GroupNormForward)
    ->Args({512, 128, 1, 0})
    ->Args({4096, 128, 1, 0})
    ->Args({4096, 128, 1, 1})
    ->Args({20 * 256, 32, 20, 0})
    ->Args({10 * 256, 64, 10, 1});

}  // namespace
}  // namespace ssli::nets
BENCHMARK_MAIN();
