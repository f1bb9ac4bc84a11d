#include "solver/replica_check.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "solver/adam_state.h"

namespace ssli::solver {

uint64_t HashFloats(const float* values, int64_t n, uint64_t hash) {
  const unsigned char* bytes = reinterpret_cast<const unsigned char*>(values);
  for (int64_t i = 0; i < n * static_cast<int64_t>(sizeof(float)); ++i) {
    hash ^= bytes[i];
    hash *= 1099511628211ull;
  }
  return hash;
}

CallbackReturnType ReplicaCheck::operator()(const IterationContext& context) {
  if (every_ <= 0 || context.record.iteration % every_ != 0) return CallbackReturnType::kContinue;
  ++checks_;
  uint64_t hash = HashFloats(context.parameters, context.num_parameters);
  if (context.state != nullptr) {
    hash = HashFloats(context.state->first_moment.data(),
                      static_cast<int64_t>(context.state->first_moment.size()), hash);
    hash = HashFloats(context.state->second_moment.data(),
                      static_cast<int64_t>(context.state->second_moment.size()), hash);
  }
  // Two exact 32-bit halves in doubles.
  const std::vector<double> mine = {static_cast<double>(hash >> 32),
                                    static_cast<double>(hash & 0xffffffffu)};
  std::vector<double> all;
  std::vector<int64_t> offsets;
  std::string error;
  if (!ranks_->AllGather(mine, &all, &offsets, &error)) {
    *context.message = "replica check: " + error;
    return CallbackReturnType::kAbort;
  }
  for (int r = 1; r < ranks_->size(); ++r) {
    if (all[2 * r] == all[0] && all[2 * r + 1] == all[1]) continue;
    char text[200];
    std::snprintf(text, sizeof text,
                  "replicas differ at step %lld: rank %d's parameters and "
                  "moments hash to "
                  "%08llx%08llx, rank 0's to %08llx%08llx",
                  static_cast<long long>(context.record.iteration), r,
                  static_cast<unsigned long long>(all[2 * r]),
                  static_cast<unsigned long long>(all[2 * r + 1]),
                  static_cast<unsigned long long>(all[0]), static_cast<unsigned long long>(all[1]));
    *context.message = text;
    return CallbackReturnType::kAbort;
  }
  return CallbackReturnType::kContinue;
}

}  // namespace ssli::solver
