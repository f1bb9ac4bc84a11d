#include "solver/gradient_sum.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nets/ssli_net.h"

namespace ssli::solver {
namespace {

// One block of 3 parameters per block id of the network, A2A to task weights included.
std::vector<nets::ParameterBlock> Blocks() {
  std::vector<nets::ParameterBlock> blocks;
  for (int b = 0; b <= nets::kTaskWeightsBlock; ++b)
    blocks.push_back({"block" + std::to_string(b), 3 * b, 3});
  return blocks;
}

TEST(GradientSumTest, OneRankKeepsTheGradientAndThePretextBlocks) {
  const std::vector<nets::ParameterBlock> blocks = Blocks();
  const int64_t n = 3 * static_cast<int64_t>(blocks.size());
  std::vector<float> gradient(n), pretext(n, 0.0f);
  for (int64_t i = 0; i < n; ++i) gradient[i] = 0.5f * static_cast<float>(i) - 3.0f;
  gradient[0] = -0.0f;  // 0 + -0 = +0, as SumInRankOrder's one-rank case
  for (int b : {static_cast<int>(nets::kA2ABlock),
                static_cast<int>(nets::PretextHeadBlock(nets::PretextTask::kClosestDistance)),
                static_cast<int>(nets::kTaskWeightsBlock)})
    for (int i = 0; i < 3; ++i) pretext[3 * b + i] = 0.25f * static_cast<float>(b + i + 1);
  std::vector<float> g = gradient, p = pretext;
  std::string error;
  ASSERT_TRUE(SumGradientAndPretext(&RankGroup::World(), blocks, g.data(), n, &p, &error)) << error;
  ASSERT_EQ(RankGroup::World().size(), 1);
  for (int64_t i = 0; i < n; ++i) {
    EXPECT_EQ(g[i], 0.0f + gradient[i]) << i;
    EXPECT_EQ(p[i], pretext[i]) << i;
  }
  EXPECT_FALSE(std::signbit(g[0]));
}

TEST(GradientSumTest, BlocksThePretextSweepCannotReachAreZero) {
  // A value outside the mask's blocks is not sent: it comes back as the
  // rank-order sum of the zeros every rank holds there.
  const std::vector<nets::ParameterBlock> blocks = Blocks();
  const int64_t n = 3 * static_cast<int64_t>(blocks.size());
  std::vector<float> g(n, 1.0f), p(n, 0.0f);
  p[3 * nets::kActorNetBlock + 1] = 7.0f;
  p[3 * nets::PretextHeadBlock(nets::PretextTask::kRangeGap)] = 2.0f;
  std::string error;
  ASSERT_TRUE(SumGradientAndPretext(&RankGroup::World(), blocks, g.data(), n, &p, &error));
  EXPECT_EQ(p[3 * nets::kActorNetBlock + 1], 0.0f);
  EXPECT_EQ(p[3 * nets::PretextHeadBlock(nets::PretextTask::kRangeGap)], 2.0f);
  for (float v : g) EXPECT_EQ(v, 1.0f);
}

}  // namespace
}  // namespace ssli::solver
