// The gradient of a cost functor with respect to all of its raw-array
// inputs by forward-mode automatic differentiation through ceres::Jet, the
// reference the tape's loss gradients are checked against.
//
// The functor is called as functor(const Jet* in_0, ..., const Jet* in_{n-1},
// Jet* cost) and must return true on success (the cost functors of this
// folder). With kStride derivative lanes per Jet, the inputs' D = sum of
// sizes directions are seeded kStride at a time, so the functor runs
// ceil(D / kStride) times -- as ceres::DynamicAutoDiffCostFunction does.
// Meant for tests and diagnostics (cost O(D^2 / kStride)), not training.
//
//   TrajectoryRegressionCost cost(truth, 6);
//   double value;
//   std::array<std::vector<double>, 1> gradient;
//   CHECK(JetGradient(cost, std::array<std::span<const double>, 1>{reg}, &value, &gradient));
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include <ceres/jet.h>

namespace ssli::losses {

namespace internal {

template <typename Functor, typename J, size_t kNumInputs, size_t... I>
bool CallWithJets(const Functor& functor, std::array<std::vector<J>, kNumInputs>& inputs, J* cost,
                  std::index_sequence<I...>) {
  return functor(static_cast<const J*>(inputs[I].data())..., cost);
}

}  // namespace internal

// False if any evaluation of the functor returns false; otherwise *cost is
// the functor's value and (*gradient)[i][j] = d cost / d inputs[i][j].
template <int kStride = 16, typename Functor, size_t kNumInputs>
bool JetGradient(const Functor& functor,
                 const std::array<std::span<const double>, kNumInputs>& inputs, double* cost,
                 std::array<std::vector<double>, kNumInputs>* gradient) {
  using J = ceres::Jet<double, kStride>;
  std::array<std::vector<J>, kNumInputs> jets;
  size_t total = 0;
  for (size_t i = 0; i < kNumInputs; ++i) {
    jets[i].resize(inputs[i].size());
    for (size_t j = 0; j < inputs[i].size(); ++j) jets[i][j] = J(inputs[i][j]);
    (*gradient)[i].assign(inputs[i].size(), 0.0);
    total += inputs[i].size();
  }
  // One pass even without inputs, for the value.
  for (size_t first = 0; first == 0 || first < total; first += kStride) {
    // Seed directions [first, first + kStride) of the concatenated inputs.
    size_t flat = 0;
    for (size_t i = 0; i < kNumInputs; ++i) {
      for (size_t j = 0; j < jets[i].size(); ++j, ++flat) {
        jets[i][j].v.setZero();
        if (flat >= first && flat < first + kStride) jets[i][j].v[flat - first] = 1.0;
      }
    }
    J value;
    if (!internal::CallWithJets(functor, jets, &value, std::make_index_sequence<kNumInputs>())) {
      return false;
    }
    *cost = value.a;
    flat = 0;
    for (size_t i = 0; i < kNumInputs; ++i) {
      for (size_t j = 0; j < jets[i].size(); ++j, ++flat) {
        if (flat >= first && flat < first + kStride) (*gradient)[i][j] = value.v[flat - first];
      }
    }
  }
  return true;
}

}  // namespace ssli::losses
