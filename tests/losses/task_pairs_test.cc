// The registry's loss side (losses/pretext_costs.h): each task reaches its
// own cost functor, and TaskPairs takes the task's label, the target's best
// mode and the mask from the right places.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "losses/pretext_costs.h"

namespace ssli::losses {
namespace {

TEST(PretextCostsTest, EachTaskVisitsItsCostFunctor) {
  const std::string expected[] = {"range_gap", "closest_distance", "direction_of_movement",
                                  "interaction_type"};
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    std::string name;
    VisitPretextCost(interact::TaskAt(t), [&]<typename Cost>() { name = Cost::kName; });
    EXPECT_EQ(name, expected[t]) << t;
  }
}

TEST(TaskPairsTest, PairsCarryTheTasksLabelMaskAndTheTargetsBestMode) {
  // Actor rows 0..3; targets 0 and 2 (best modes 4 and -1).
  std::vector<BestMode> best(4);
  best[0].mode = 4;
  best[2].mode = -1;
  const std::vector<nets::ActorPair> pairs = {{0, 1}, {0, 3}, {2, 3}};
  std::vector<interact::PretextLabels> labels(3);
  labels[0][interact::PretextTask::kRangeGap] = {true, 12.5};
  labels[0][interact::PretextTask::kDirectionOfMovement] = {true, interact::kDmClosing};
  labels[1][interact::PretextTask::kRangeGap] = {false, 3.0};
  labels[1][interact::PretextTask::kDirectionOfMovement] = {true, interact::kDmReceding};
  labels[2][interact::PretextTask::kDirectionOfMovement] = {true, interact::kDmSteady};

  const std::vector<RangeGapPair> rg =
      TaskPairs<RangeGapPair>(interact::PretextTask::kRangeGap, pairs, labels, best);
  ASSERT_EQ(rg.size(), 3u);
  EXPECT_EQ(rg[0].target, 0);
  EXPECT_EQ(rg[0].mode, 4);
  EXPECT_TRUE(rg[0].valid);
  EXPECT_EQ(rg[0].label, 12.5);
  EXPECT_FALSE(rg[1].valid);
  EXPECT_EQ(rg[1].label, 3.0);
  EXPECT_EQ(rg[2].target, 2);
  EXPECT_EQ(rg[2].mode, -1);

  const std::vector<ClassPair> dm =
      TaskPairs<ClassPair>(interact::PretextTask::kDirectionOfMovement, pairs, labels, best);
  ASSERT_EQ(dm.size(), 3u);
  EXPECT_EQ(dm[0].label, interact::kDmClosing);
  EXPECT_EQ(dm[1].label, interact::kDmReceding);
  EXPECT_TRUE(dm[1].valid);
  EXPECT_EQ(dm[2].label, interact::kDmSteady);
  EXPECT_FALSE(IsScored(dm[2]));  // the target has no best mode
}

}  // namespace
}  // namespace ssli::losses
