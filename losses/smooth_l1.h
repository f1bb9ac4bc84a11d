// PyTorch's SmoothL1Loss of one difference d (SPEC §6, beta = 1):
//   0.5 d^2 / beta   if |d| < beta,
//   |d| - 0.5 beta   otherwise,
// continuous with a continuous first derivative (d / beta, then sign(d)).
//
//   T cost = SmoothL1(prediction - label, 1.0);
//   double slope = SmoothL1Derivative(prediction - label, 1.0);
#pragma once

#include <glog/logging.h>

#include "losses/scalar_part.h"

namespace ssli::losses {

inline constexpr double kSmoothL1Beta = 1.0;  // SPEC §6, LaneGCN's nn.SmoothL1Loss default

// beta > 0. The branch is chosen on the value part (see scalar_part.h).
template <typename T>
T SmoothL1(const T& d, double beta = kSmoothL1Beta) {
  DCHECK_GT(beta, 0.0);
  const double v = ScalarPart(d);
  if (v < beta && v > -beta) return T(0.5 / beta) * d * d;
  return (v >= 0.0 ? d : -d) - T(0.5 * beta);
}

// d SmoothL1 / d d: d / beta inside the quadratic zone, sign(d) outside.
inline double SmoothL1Derivative(double d, double beta = kSmoothL1Beta) {
  if (d < beta && d > -beta) return d / beta;
  return d >= 0.0 ? 1.0 : -1.0;
}

}  // namespace ssli::losses
