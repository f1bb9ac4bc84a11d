#include "solver/gradient_norms.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace ssli::solver {
namespace {

TEST(GradientNormsTest, BlockNormsAndTotalWhetherOrNotBlocksTileTheVector) {
  const std::vector<float> g = {3, 4, 0, 12, 5};
  std::vector<double> norms;
  // Tiling blocks: the total comes from the blocks' sums.
  EXPECT_DOUBLE_EQ(SquaredNormAndBlockNorms(g.data(), 5, {{"a", 0, 2}, {"b", 2, 3}}, &norms),
                   194.0);
  EXPECT_EQ(norms, (std::vector<double>{5.0, 13.0}));
  // Blocks out of order, elements 2 and 4 uncovered: the total is still of everything.
  EXPECT_DOUBLE_EQ(SquaredNormAndBlockNorms(g.data(), 5, {{"b", 3, 1}, {"a", 0, 2}}, &norms),
                   194.0);
  EXPECT_EQ(norms, (std::vector<double>{12.0, 5.0}));
  EXPECT_DOUBLE_EQ(GradientNorm(g.data(), 3, 2), 13.0);
}

TEST(GradientNormsTest, NonFiniteEntriesMakeTheSquaredNormNonFinite) {
  std::vector<float> g = {1, std::numeric_limits<float>::max(), 2};
  std::vector<double> norms;
  EXPECT_TRUE(std::isfinite(SquaredNormAndBlockNorms(g.data(), 3, {}, &norms)));  // no overflow
  g[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(SquaredNormAndBlockNorms(g.data(), 3, {{"all", 0, 3}}, &norms)));
  g[2] = -std::numeric_limits<float>::infinity();
  EXPECT_TRUE(std::isinf(SquaredNormAndBlockNorms(g.data(), 3, {{"all", 0, 3}}, &norms)));
}

TEST(GradientNormsTest, FingerprintListsBlocksAndTotal) {
  EXPECT_EQ(ParameterBlocksFingerprint({{"actor_net", 0, 10}, {"header", 10, 5}}, 15),
            "actor_net:10,header:5|15");
}

}  // namespace
}  // namespace ssli::solver
