// The plain value of a scalar the cost functors are templated on: the
// number itself for float / double, the value part `.a` of a ceres::Jet
// (recursively, so nested Jets work too).
//
// Cost functors take their discrete decisions (best mode, which hinge terms
// are active, which Smooth-L1 branch applies) on ScalarPart() values, so the
// decisions are the same for every scalar type and a Jet carries exactly the
// derivative of the selected branch. Duck-typed on `.a` so this header needs
// no Ceres include.
//
//   double v = ssli::losses::ScalarPart(jet);       // jet.a
//   if (!ssli::losses::IsFiniteScalar(cost)) return false;
//
// Cost functors return false (evaluation failed) when an input or the cost
// is not finite, rather than let a NaN hide behind a comparison.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

namespace ssli::losses {

template <typename T>
double ScalarPart(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return ScalarPart(x.a);
  }
}

// True if the value part is finite (a Jet's derivative part is not checked:
// the solver checks the gradient it is handed).
template <typename T>
bool IsFiniteScalar(const T& x) {
  return std::isfinite(ScalarPart(x));
}

// True if the value parts of x[0..n) are all finite.
template <typename T>
bool AllFiniteScalars(const T* x, int64_t n) {
  for (int64_t i = 0; i < n; ++i) {
    if (!IsFiniteScalar(x[i])) return false;
  }
  return true;
}

}  // namespace ssli::losses
