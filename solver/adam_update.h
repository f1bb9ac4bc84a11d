// One Adam step on a flat float vector, with PyTorch's torch.optim.Adam formula
// (no weight decay, no amsgrad), in float:
//   m = beta1 m + (1 - beta1) g
//   v = beta2 v + (1 - beta2) g^2
//   p -= (lr / (1 - beta1^t)) * m / (sqrt(v) / sqrt(1 - beta2^t) + eps)
// with t the 1-based count of updates including this one. Element-wise, so
// the result does not depend on threads.
//
//   AdamUpdate({.learning_rate = 1e-3, .beta1 = 0.9, .beta2 = 0.999, .epsilon = 1e-8},
//              /*step=*/1, n, gradient, m, v, parameters);
#pragma once

#include <cstdint>

namespace ssli::solver {

struct AdamStepConstants {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

// step >= 1; all arrays have n values; m and v are updated in place.
void AdamUpdate(const AdamStepConstants& constants, int64_t step, int64_t n, const float* gradient,
                float* first_moment, float* second_moment, float* parameters);

}  // namespace ssli::solver
