// Whether a tape value holds only finite numbers: the objectives' check of the
// network's outputs before a loss is formed from them (a non-finite output
// ends the evaluation with a stated reason, not a NaN loss).
#ifndef SSLI_SOLVER_FINITE_VAR_H_
#define SSLI_SOLVER_FINITE_VAR_H_

#include <algorithm>
#include <cmath>

#include "nets/tape.h"

namespace ssli::solver {

// True for an invalid (absent) Var: there is nothing non-finite in it.
inline bool AllFinite(const nets::Var<float>& v) {
  if (!v.valid()) return true;
  return std::all_of(v.value(), v.value() + v.size(), [](float x) { return std::isfinite(x); });
}

}  // namespace ssli::solver

#endif  // SSLI_SOLVER_FINITE_VAR_H_
