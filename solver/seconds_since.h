// Wall time since a steady-clock instant, in seconds: the unit of every
// timing field of the training summaries (solver/net_trainer.h).
#pragma once

#include <chrono>

namespace ssli::solver {

inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace ssli::solver
