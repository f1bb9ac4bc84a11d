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
  std::vector<float> y_storage(n + 1024), inv_std(shape.rows / shape.rows_per_sample);
  float* y_data = y_storage.data() + state.range(4);
  for (auto _ : state) {
    kernels::GroupNormForward(shape, x.data(), gamma.data(), beta.data(),
                              residual ? res.data() : nullptr, /*relu=*/true, 1e-5f, nullptr,
                              inv_std.data(), y_data);
    benchmark::DoNotOptimize(y_data);
  }
  state.SetItemsProcessed(state.iterations() * shape.rows);
  state.SetLabel(kernels::IsaDescription());
}
BENCHMARK(BM_GroupNormForward)
    ->Args({512, 128, 1, 0, 0})
    ->Args({512, 128, 1, 0, 16})
    ->Args({512, 128, 1, 0, 272})
    ->Args({4096, 128, 1, 0, 0})
    ->Args({4096, 128, 1, 1, 0})
    ->Args({20 * 256, 32, 20, 0, 0})
    ->Args({10 * 256, 64, 10, 1, 0});

// RoundRowsToBfloat16 (a product's activation operand): Args = rows, cols.
void BM_RoundRowsToBfloat16(benchmark::State& state) {
  kernels::SetNumThreads(1);
  const int64_t rows = state.range(0), cols = state.range(1);
  const std::vector<float> x = RandomValues(rows * cols, 5);
  std::vector<uint16_t> out(rows * cols);
  for (auto _ : state) {
    kernels::RoundRowsToBfloat16(rows, cols, x.data(), cols, out.data(), cols);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * rows);
  state.SetLabel(kernels::IsaDescription());
}
BENCHMARK(BM_RoundRowsToBfloat16)->Args({512, 128})->Args({4096, 128});

// Im2Col1dToBfloat16 (a Conv1d's columns): Args = sequences, steps, channels,
// stride; kernel 3, padding 1 (ActorNet's Conv1d blocks).
void BM_Im2Col1dToBfloat16(benchmark::State& state) {
  kernels::SetNumThreads(1);
  const int64_t n = state.range(0), steps = state.range(1), c = state.range(2),
                stride = state.range(3);
  const int64_t kernel = 3, padding = 1, out_steps = (steps + 2 * padding - kernel) / stride + 1;
  const std::vector<float> x = RandomValues(n * steps * c, 6);
  std::vector<uint16_t> cols(n * out_steps * c * kernel);
  for (auto _ : state) {
    kernels::Im2Col1dToBfloat16(n, steps, c, kernel, stride, padding, out_steps, x.data(),
                                cols.data());
    benchmark::DoNotOptimize(cols.data());
  }
  state.SetItemsProcessed(state.iterations() * n * out_steps);
  state.SetLabel(kernels::IsaDescription());
}
BENCHMARK(BM_Im2Col1dToBfloat16)
    ->Args({160, 20, 32, 1})
    ->Args({160, 10, 64, 1})
    ->Args({160, 20, 32, 2});

// GroupNormBackward as training runs it after a ReLU and a residual: Args =
// rows, cols (one group, one row per sample).
void BM_GroupNormBackward(benchmark::State& state) {
  kernels::SetNumThreads(1);
  kernels::GroupNormShape shape;
  shape.rows = state.range(0);
  shape.cols = state.range(1);
  const int64_t n = shape.rows * shape.cols;
  const std::vector<float> dy = RandomValues(n, 7), y = RandomValues(n, 8),
                           xhat = RandomValues(n, 9), inv_std = RandomValues(shape.rows, 10),
                           gamma = RandomValues(shape.cols, 11);
  std::vector<float> dx(n), dres(n), dgamma(shape.cols), dbeta(shape.cols);
  for (auto _ : state) {
    kernels::GroupNormBackward(shape, dy.data(), y.data(), xhat.data(), inv_std.data(),
                               gamma.data(), /*relu=*/true, dx.data(), /*accumulate_dx=*/false,
                               dres.data(), /*accumulate_residual=*/true, dgamma.data(),
                               dbeta.data());
    benchmark::DoNotOptimize(dx.data());
  }
  state.SetItemsProcessed(state.iterations() * shape.rows);
  state.SetLabel(kernels::IsaDescription());
}
BENCHMARK(BM_GroupNormBackward)->Args({512, 128})->Args({4096, 128})->Args({40960, 128});

// The cost of one small kernel call on one thread (an evaluation's worker
// makes about a million): Relu of `n` values. Before the kernels' loops
// stopped entering one-thread OpenMP regions it was ~1.1 us more than the
// work (docs/kernels.md, "Regions of one thread").
void BM_OneThreadKernelCall(benchmark::State& state) {
  kernels::SetNumThreads(1);
  const int64_t n = state.range(0);
  const std::vector<float> x = RandomValues(n, 12);
  std::vector<float> y(n);
  for (auto _ : state) {
    kernels::Relu(n, x.data(), y.data());
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(kernels::IsaDescription());
}
BENCHMARK(BM_OneThreadKernelCall)->Arg(128)->Arg(65536);

// ReluBackward on `n` values whose signs are random (as a ReLU layer's
// outputs): until its loop read dy on every value it was compiled scalar,
// with a branch per value (docs/kernels.md, "ReLU backward"). Args = n,
// accumulate (0/1).
void BM_ReluBackward(benchmark::State& state) {
  kernels::SetNumThreads(1);
  const int64_t n = state.range(0);
  const std::vector<float> y = RandomValues(n, 13), dy = RandomValues(n, 14);
  std::vector<float> dx(n);
  for (auto _ : state) {
    kernels::ReluBackward(n, y.data(), dy.data(), dx.data(), state.range(1) != 0);
    benchmark::DoNotOptimize(dx.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.SetLabel(kernels::IsaDescription());
}
BENCHMARK(BM_ReluBackward)->Args({65536, 0})->Args({20480 * 128, 0})->Args({20480 * 128, 1});

}  // namespace
}  // namespace ssli::nets
BENCHMARK_MAIN();
