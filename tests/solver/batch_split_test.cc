// SplitByCost / RankRange (solver/batch_split.h) and CapThreads
// (solver/cpu_budget.h), with boundaries worked out by hand.
#include "solver/batch_split.h"

#include <vector>

#include <gtest/gtest.h>

#include "solver/cpu_budget.h"

namespace ssli::solver {
namespace {

TEST(BatchSplitTest, BoundariesFollowTheCumulativeCost) {
  // Cumulative 1, 2, 3, 7, 8 of 8: the half (4) is closest to 3 (after 3
  // samples).
  const std::vector<double> costs = {1, 1, 1, 4, 1};
  EXPECT_EQ(SplitByCost(costs, 2), (std::vector<int>{0, 3, 5}));
  EXPECT_EQ(SplitByCost(costs, 1), (std::vector<int>{0, 5}));
  // Equal costs: equal parts.
  EXPECT_EQ(SplitByCost(std::vector<double>(6, 2.0), 3), (std::vector<int>{0, 2, 4, 6}));
}

TEST(BatchSplitTest, EveryPartGetsASceneWhileThereAreEnough) {
  const std::vector<double> costs = {100, 1, 1};
  EXPECT_EQ(SplitByCost(costs, 3), (std::vector<int>{0, 1, 2, 3}));
}

TEST(BatchSplitTest, FewerScenesThanPartsLeavesTheLastPartsEmpty) {
  EXPECT_EQ(SplitByCost(std::vector<double>{5, 5}, 4), (std::vector<int>{0, 1, 2, 2, 2}));
  EXPECT_EQ(SplitByCost(std::vector<double>{}, 2), (std::vector<int>{0, 0, 0}));
}

TEST(BatchSplitTest, RankRangesAreContiguousAndCoverEverything) {
  int64_t first, last;
  RankRange(5, 0, 2, &first, &last);
  EXPECT_EQ(first, 0);
  EXPECT_EQ(last, 2);
  RankRange(5, 1, 2, &first, &last);
  EXPECT_EQ(first, 2);
  EXPECT_EQ(last, 5);
}

TEST(CpuBudgetTest, ThreadsAreCappedAtTheAvailableCpus) {
  const int cpus = AvailableCpus();
  ASSERT_GE(cpus, 1);
  std::string note;
  EXPECT_EQ(CapThreads(1, &note), 1);
  EXPECT_TRUE(note.empty());
  EXPECT_EQ(CapThreads(1000, &note), cpus);
  EXPECT_NE(note.find("1000 requested, " + std::to_string(cpus) + " used"), std::string::npos)
      << note;
}

}  // namespace
}  // namespace ssli::solver
