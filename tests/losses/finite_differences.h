// Central finite differences of a cost functor over its raw-array inputs
// (tests only), the second method the Jet gradients are compared with:
// d cost / d x_j ~ (f(x + h e_j) - f(x - h e_j)) / 2h, in double.
//
//   std::array<std::vector<double>, 1> fd;
//   ASSERT_TRUE(CentralDifferences(cost, {std::span<const double>(reg)}, 1e-6, &fd));
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <utility>
#include <vector>

namespace ssli::losses::test {

template <typename Functor, size_t kNumInputs, size_t... I>
bool CallWithDoubles(const Functor& f, const std::array<std::vector<double>, kNumInputs>& in,
                     double* cost, std::index_sequence<I...>) {
  return f(static_cast<const double*>(in[I].data())..., cost);
}

template <typename Functor, size_t kNumInputs>
bool Evaluate(const Functor& f, const std::array<std::vector<double>, kNumInputs>& in,
              double* cost) {
  return CallWithDoubles(f, in, cost, std::make_index_sequence<kNumInputs>());
}

template <typename Functor, size_t kNumInputs>
bool CentralDifferences(const Functor& f,
                        const std::array<std::span<const double>, kNumInputs>& inputs, double h,
                        std::array<std::vector<double>, kNumInputs>* gradient) {
  std::array<std::vector<double>, kNumInputs> x;
  for (size_t i = 0; i < kNumInputs; ++i) x[i].assign(inputs[i].begin(), inputs[i].end());
  for (size_t i = 0; i < kNumInputs; ++i) {
    (*gradient)[i].assign(x[i].size(), 0.0);
    for (size_t j = 0; j < x[i].size(); ++j) {
      const double original = x[i][j];
      double plus, minus;
      x[i][j] = original + h;
      if (!Evaluate(f, x, &plus)) return false;
      x[i][j] = original - h;
      if (!Evaluate(f, x, &minus)) return false;
      x[i][j] = original;
      (*gradient)[i][j] = (plus - minus) / (2 * h);
    }
  }
  return true;
}

// n values uniform in [lo, hi), deterministic in seed.
inline std::vector<double> UniformValues(int64_t n, uint64_t seed, double lo, double hi) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

}  // namespace ssli::losses::test
