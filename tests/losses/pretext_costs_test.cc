#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "losses/closest_distance_cost.h"
#include "losses/direction_of_movement_cost.h"
#include "losses/interaction_type_cost.h"
#include "losses/pretext_pair.h"
#include "losses/range_gap_cost.h"

namespace ssli::losses {
namespace {

// Six pairs, K = 2: target 0 has one scored and one masked pair, target 5
// three scored pairs, target 7 one pair but no best mode.
std::vector<RangeGapPair> RangeGapPairs() {
  return {{.target = 0, .mode = 1, .valid = true, .label = 3.0},
          {.target = 0, .mode = 1, .valid = false, .label = 100.0},
          {.target = 5, .mode = 0, .valid = true, .label = 10.0},
          {.target = 5, .mode = 0, .valid = true, .label = 10.0},
          {.target = 5, .mode = 0, .valid = true, .label = 1.0},
          {.target = 7, .mode = -1, .valid = true, .label = 2.0}};
}

TEST(PretextPairWeightsTest, MeanOverEachTargetsScoredPairsThenOverTargets) {
  const std::vector<double> w = PretextPairWeights(RangeGapPairs());
  const std::vector<double> expected = {0.5, 0, 1.0 / 6, 1.0 / 6, 1.0 / 6, 0};
  ASSERT_EQ(w.size(), expected.size());
  for (size_t i = 0; i < w.size(); ++i) EXPECT_DOUBLE_EQ(w[i], expected[i]) << i;
}

TEST(RangeGapCostTest, HandComputedValueSkipsMaskedPairsAndModelessTargets) {
  RangeGapCost cost(RangeGapPairs(), 2);
  EXPECT_EQ(cost.num_scored_pairs(), 4);
  const std::vector<double> rg = {9,   3.5,   // pair 0, mode 1: d = 0.5 -> 0.125
                                  0,   50,    // masked
                                  12,  0,     // mode 0: d = 2 -> 1.5
                                  10,  7,     // d = 0 -> 0
                                  1.5, 0,     // d = 0.5 -> 0.125
                                  100, 100};  // target without best mode
  // Target 0: 0.125; target 5: (1.5 + 0 + 0.125) / 3; mean of both = 1/3.
  double value = 0;
  ASSERT_TRUE(cost(rg.data(), &value));
  EXPECT_NEAR(value, 1.0 / 3.0, 1e-12);
  std::vector<float> rgf(rg.begin(), rg.end());
  float valuef = 0;
  ASSERT_TRUE(cost(rgf.data(), &valuef));
  EXPECT_NEAR(valuef, 1.0 / 3.0, 1e-6);
}

TEST(RangeGapCostTest, NothingScoredCostsZeroAndNonFiniteFails) {
  std::vector<RangeGapPair> pairs = {{.target = 0, .mode = 0, .valid = false, .label = 1}};
  RangeGapCost cost(pairs, 1);
  std::vector<double> rg = {4.0};
  double value = -1;
  ASSERT_TRUE(cost(rg.data(), &value));
  EXPECT_EQ(value, 0.0);
  rg[0] = std::numeric_limits<double>::quiet_NaN();  // even an unscored output
  EXPECT_FALSE(cost(rg.data(), &value));
}

TEST(ClosestDistanceCostTest, HandComputedCrossEntropy) {
  // K = 2, 4 classes. Pair 0 (target 3, mode 0): uniform logits, class 2 ->
  // log 4. Pair 1 (target 3, mode 1): logits log(1..4), class 3 -> -log 0.4.
  // Pair 2 (target 8, mode 1): class 0 of logits (log 1, log 2, log 3, log 4) -> log 10.
  const std::vector<ClassPair> pairs = {{.target = 3, .mode = 0, .valid = true, .label = 2},
                                        {.target = 3, .mode = 1, .valid = true, .label = 3},
                                        {.target = 8, .mode = 1, .valid = true, .label = 0}};
  ClosestDistanceCost cost(pairs, 2);
  const double l1 = 0, l2 = std::log(2.0), l3 = std::log(3.0), l4 = std::log(4.0);
  const std::vector<double> logits = {7,  7,  7,  7,  9,  -9, 9,  -9,   // pair 0: modes 0, 1
                                      50, 50, 50, 50, l1, l2, l3, l4,   // pair 1
                                      0,  0,  0,  0,  l1, l2, l3, l4};  // pair 2
  const double expected = 0.5 * (0.5 * (std::log(4.0) - std::log(0.4)) + std::log(10.0));
  double value = 0;
  ASSERT_TRUE(cost(logits.data(), &value));
  EXPECT_NEAR(value, expected, 1e-12);
}

TEST(DirectionOfMovementCostTest, LargeLogitsStayFinite) {
  // 3 classes, K = 1: logits (1000, 0, 0) for class 1 cost 1000 + log(1 + 2 e^-1000)
  // = 1000 in double; a naive exp(1000) would overflow.
  const std::vector<ClassPair> pairs = {{.target = 0, .mode = 0, .valid = true, .label = 1}};
  DirectionOfMovementCost cost(pairs, 1);
  const std::vector<double> logits = {1000, 0, 0};
  double value = 0;
  ASSERT_TRUE(cost(logits.data(), &value));
  EXPECT_DOUBLE_EQ(value, 1000.0);
  const std::vector<float> logitsf = {1000, 0, 0};
  float valuef = 0;
  ASSERT_TRUE(cost(logitsf.data(), &valuef));
  EXPECT_FLOAT_EQ(valuef, 1000.0f);
}

TEST(InteractionTypeCostTest, FiveClassesSelectedByBestModeAndMasked) {
  // K = 3, 5 classes. Pair 0 scored at mode 2: logits all 0 -> log 5. Pair 1
  // masked. Pair 2 (another target) scored at mode 0: class 4 of (0, 0, 0, 0,
  // log 6) -> -log(6 / 10).
  const std::vector<ClassPair> pairs = {{.target = 1, .mode = 2, .valid = true, .label = 0},
                                        {.target = 1, .mode = 2, .valid = false, .label = 4},
                                        {.target = 2, .mode = 0, .valid = true, .label = 4}};
  InteractionTypeCost cost(pairs, 3);
  EXPECT_EQ(cost.num_scored_pairs(), 2);
  std::vector<double> logits(3 * 3 * 5, 3.0);
  for (int c = 0; c < 5; ++c) logits[(0 * 3 + 2) * 5 + c] = 0.0;
  for (int c = 0; c < 5; ++c) logits[(2 * 3 + 0) * 5 + c] = 0.0;
  logits[(2 * 3 + 0) * 5 + 4] = std::log(6.0);
  logits[(0 * 3 + 0) * 5 + 0] = -40;  // unselected modes of pair 0 must not matter
  double value = 0;
  ASSERT_TRUE(cost(logits.data(), &value));
  EXPECT_NEAR(value, 0.5 * (std::log(5.0) - std::log(0.6)), 1e-12);
}

TEST(ClassCostsTest, ClassCountsMatchTheLabelVocabulary) {
  EXPECT_EQ(ClosestDistanceCost::kNumClasses, 4);
  EXPECT_EQ(DirectionOfMovementCost::kNumClasses, 3);
  EXPECT_EQ(InteractionTypeCost::kNumClasses, 5);
}

}  // namespace
}  // namespace ssli::losses
