#include "solver/validation_scorer.h"

#include <cstdio>

namespace ssli::solver {

std::string ValidationMetrics::ToString() const {
  char buffer[200];
  std::snprintf(buffer, sizeof(buffer),
                "minFDE_6 %.3f m  MR_6 %.1f %%  minADE_6 %.3f m  minFDE_1 %.3f "
                "m  (%d targets",
                min_fde_6, 100.0 * miss_rate_6, min_ade_6, min_fde_1, count);
  std::string s = buffer;
  if (non_finite > 0) s += ", " + std::to_string(non_finite) + " non-finite";
  return s + ")";
}

}  // namespace ssli::solver
