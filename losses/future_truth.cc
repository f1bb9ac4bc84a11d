#include "losses/future_truth.h"

#include <glog/logging.h>

namespace ssli::losses {

FutureTruth::FutureTruth(int num_actors, int num_steps, const float* future,
                         const float* future_valid)
    : num_actors_(num_actors), num_steps_(num_steps) {
  CHECK_GE(num_actors, 0);
  CHECK_GE(num_steps, 1);
  CHECK(num_actors == 0 || (future != nullptr && future_valid != nullptr));
  const int64_t cells = static_cast<int64_t>(num_actors) * num_steps;
  positions_.assign(future, future + 2 * cells);
  valid_.resize(cells);
  last_valid_.assign(num_actors, -1);
  for (int i = 0; i < num_actors; ++i) {
    for (int t = 0; t < num_steps; ++t) {
      const bool v = future_valid[Index(i, t)] > 0.5f;
      valid_[Index(i, t)] = v ? 1 : 0;
      if (v) {
        last_valid_[i] = t;
        ++num_valid_steps_;
      }
    }
    if (last_valid_[i] >= 0) ++num_actors_with_future_;
  }
}

}  // namespace ssli::losses
