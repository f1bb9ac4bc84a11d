// kernels::ReluBackward against its definition, dx (+)= (y > 0 ? dy : 0),
// bit for bit: on every length up to past four AVX-512 vectors (the vector
// body and its tail), on one thread and split over two, and on the values a
// select keeps apart from a multiplication by a 0/1 mask (an infinite or NaN
// dy where y <= 0 gives 0, a NaN y gives 0).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "nets/kernels/kernels.h"

namespace ssli::nets {
namespace {

float Definition(float y, float dy) { return y > 0.0f ? dy : 0.0f; }

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

std::vector<float> RandomValues(int64_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& e : v) e = uniform(rng);
  return v;
}

// Checks ReluBackward on y, dy (both accumulate modes) against Definition.
void ExpectDefinition(const std::vector<float>& y, const std::vector<float>& dy) {
  const int64_t n = static_cast<int64_t>(y.size());
  std::vector<float> dx(n, 7.0f);
  kernels::ReluBackward(n, y.data(), dy.data(), dx.data(), /*accumulate=*/false);
  std::vector<float> acc = RandomValues(n, 5);
  const std::vector<float> before = acc;
  kernels::ReluBackward(n, y.data(), dy.data(), acc.data(), /*accumulate=*/true);
  for (int64_t i = 0; i < n; ++i) {
    ASSERT_TRUE(SameBits(dx[i], Definition(y[i], dy[i])))
        << "n=" << n << " i=" << i << " y=" << y[i] << " dy=" << dy[i] << " dx=" << dx[i];
    ASSERT_TRUE(SameBits(acc[i], before[i] + Definition(y[i], dy[i])))
        << "accumulating, n=" << n << " i=" << i;
  }
}

TEST(ElementwiseKernelTest, ReluBackwardPassesDyWhereYIsPositiveOnEveryLength) {
  kernels::SetNumThreads(1);
  for (int64_t n = 0; n <= 67; ++n) {
    ExpectDefinition(RandomValues(n, static_cast<uint32_t>(10 + n)),
                     RandomValues(n, static_cast<uint32_t>(100 + n)));
  }
}

TEST(ElementwiseKernelTest, ReluBackwardSplitOverTwoThreadsKeepsTheDefinition) {
  kernels::SetNumThreads(2);
  const int64_t n = 3 * 65536 + 5;  // enough work for kernels' Parallel
  ExpectDefinition(RandomValues(n, 1), RandomValues(n, 2));
  kernels::SetNumThreads(1);
}

TEST(ElementwiseKernelTest, ReluBackwardSelectsRatherThanMultipliesByTheMask) {
  kernels::SetNumThreads(1);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float denormal = std::numeric_limits<float>::denorm_min();
  // y, dy pairs, repeated past a vector so that the vector body sees them.
  const std::vector<std::pair<float, float>> cases = {
      {-1.0f, inf}, {-1.0f, nan}, {0.0f, -inf},     {-0.0f, nan},      {nan, 2.0f},   {nan, inf},
      {1.0f, nan},  {1.0f, inf},  {denormal, 3.0f}, {-denormal, 3.0f}, {0.5f, -0.0f}, {inf, 4.0f}};
  std::vector<float> y, dy;
  for (int repeat = 0; repeat < 6; ++repeat) {
    for (const auto& [yv, dyv] : cases) {
      y.push_back(yv);
      dy.push_back(dyv);
    }
  }
  std::vector<float> dx(y.size());
  kernels::ReluBackward(static_cast<int64_t>(y.size()), y.data(), dy.data(), dx.data(), false);
  for (size_t i = 0; i < y.size(); ++i) {
    const auto& [yv, dyv] = cases[i % cases.size()];
    if (yv > 0.0f) {
      EXPECT_TRUE(SameBits(dx[i], dyv) || (std::isnan(dx[i]) && std::isnan(dyv)))
          << "y=" << yv << " dy=" << dyv << " dx=" << dx[i];
    } else {
      EXPECT_TRUE(SameBits(dx[i], 0.0f)) << "y=" << yv << " dy=" << dyv << " dx=" << dx[i];
    }
  }
  ExpectDefinition(y, dy);
}

}  // namespace
}  // namespace ssli::nets
