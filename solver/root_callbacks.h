// Iteration callbacks that only the job's rank 0 runs (checkpoints, the
// training log, the progress line: what writes files or the terminal),
// with their decision shared: every rank continues, terminates or aborts
// as rank 0's callbacks said, with their message, at the same iteration.
// Without that, a failed write on rank 0 would end its loop while the
// other ranks wait for it in the next gradient sum.
//
//   RootCallbacks root(&ranks, {&checkpoints, &log, &progress});
//   adam.callbacks = {&data_errors, &validation, &root};
#pragma once

#include <vector>

#include "solver/iteration_callback.h"
#include "solver/rank_group.h"

namespace ssli::solver {

class RootCallbacks final : public IterationCallback {
 public:
  // `callbacks` run in order on rank 0 (the first that does not continue
  // decides); not owned.
  RootCallbacks(RankGroup* ranks, std::vector<IterationCallback*> callbacks)
      : ranks_(ranks), callbacks_(std::move(callbacks)) {}

  CallbackReturnType operator()(const IterationContext& context) override;

 private:
  RankGroup* ranks_;
  std::vector<IterationCallback*> callbacks_;
};

}  // namespace ssli::solver
