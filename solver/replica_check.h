// The debug check that data parallelism keeps every rank's model the same:
// every `every` iterations, a 64-bit FNV-1a hash of the parameters and the
// Adam moments is compared across ranks, and the run aborts if any rank's
// differs ("replicas differ at step S: rank 1 hash ... , rank 0 ...").
// Identical replicas are a consequence of the identical summed gradient
// and update; the check catches a broken reduction or a rank that read
// other data. Costs one pass over 3 x the parameters and a few bytes of
// communication per check.
//
//   ReplicaCheck check(&ranks, /*every=*/100);
//   adam.callbacks.push_back(&check);
#pragma once

#include <cstdint>

#include "solver/iteration_callback.h"
#include "solver/rank_group.h"

namespace ssli::solver {

// FNV-1a over the bytes of `values` (n floats), continuing from `hash`.
uint64_t HashFloats(const float* values, int64_t n, uint64_t hash = 1469598103934665603ull);

class ReplicaCheck final : public IterationCallback {
 public:
  ReplicaCheck(RankGroup* ranks, int64_t every) : ranks_(ranks), every_(every) {}
  CallbackReturnType operator()(const IterationContext& context) override;
  int64_t checks() const { return checks_; }

 private:
  RankGroup* ranks_;
  int64_t every_;
  int64_t checks_ = 0;
};

}  // namespace ssli::solver
