// LocalShards (net_trainer.h): an explicit --shards stays; the default is
// nets::DefaultShardCount of the solver's batch over ranks x threads,
// divided among the ranks, and the trainer's objective runs that many.
#include <gtest/gtest.h>

#include "nets/kernels/kernels.h"
#include "solver/cpu_budget.h"
#include "solver/net_trainer.h"

namespace ssli::solver {
namespace {

NetTrainingOptions WithThreads(int threads, int shards = 0) {
  NetTrainingOptions o;
  o.adam.batch_size = 32;
  o.threads = threads;
  o.shards = shards;
  return o;
}

TEST(LocalShardsTest, AnExplicitCountStays) {
  EXPECT_EQ(LocalShards(WithThreads(2, 3), 1), 3);
  EXPECT_EQ(LocalShards(WithThreads(1, 1), 1), 1);
  EXPECT_EQ(LocalShards(WithThreads(1, 2), 4), 2);
}

TEST(LocalShardsTest, TheDefaultIsFourScenesAShardWhateverThePowerOfTwoThreads) {
  for (int threads : {1, 2, 4, 8}) EXPECT_EQ(LocalShards(WithThreads(threads), 1), 8) << threads;
  EXPECT_EQ(LocalShards(WithThreads(3), 1), 9);    // a multiple of the threads
  EXPECT_EQ(LocalShards(WithThreads(16), 1), 16);  // at least one per thread
}

TEST(LocalShardsTest, TheDefaultIsSplitAmongTheRanks) {
  EXPECT_EQ(LocalShards(WithThreads(1), 2), 4);  // 8 in all
  EXPECT_EQ(LocalShards(WithThreads(2), 2), 4);
  EXPECT_EQ(LocalShards(WithThreads(1), 16), 1);  // at least one per rank
}

TEST(LocalShardsTest, LbfgsCountsItsOwnBatch) {
  NetTrainingOptions o = WithThreads(1);
  o.solver = TrainingSolver::kLbfgs;
  o.lbfgs_batch_size = 12;
  EXPECT_EQ(LocalShards(o, 1), 3);
  o.lbfgs_batch_size = 100000;  // bounded as an explicit count is
  EXPECT_EQ(LocalShards(o, 1), kMaxThreads);
}

TEST(LocalShardsTest, TheTrainersObjectiveRunsTheDefaultCount) {
  EXPECT_EQ(PrepareTrainingObjective(WithThreads(2), nullptr).shards, 8);
  EXPECT_EQ(PrepareTrainingObjective(WithThreads(2, 1), nullptr).shards, 1);
  nets::kernels::SetNumThreads(1);  // the other tests of this binary run one kernel thread
}

}  // namespace
}  // namespace ssli::solver
