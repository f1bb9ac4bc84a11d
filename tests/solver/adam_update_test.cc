#include "solver/adam_update.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace ssli::solver {
namespace {

TEST(AdamUpdateTest, FirstStepMovesEachParameterByTheLearningRateAgainstTheGradient) {
  // t = 1: m_hat = g, v_hat = g^2, so the step is lr * g / (|g| + eps).
  std::vector<float> p = {1.0f, -2.0f, 0.5f}, m(3, 0.0f), v(3, 0.0f);
  const std::vector<float> g = {-215.6f, 3e-4f, 88.0f};
  AdamUpdate({.learning_rate = 1e-3}, 1, 3, g.data(), m.data(), v.data(), p.data());
  EXPECT_NEAR(p[0], 1.0 + 1e-3, 2.5e-7);  // a few float ulps
  EXPECT_NEAR(p[1], -2.0 - 1e-3 * 3e-4 / (3e-4 + 1e-8), 2.5e-7);
  EXPECT_NEAR(p[2], 0.5 - 1e-3, 2.5e-7);
  EXPECT_NEAR(m[0], 0.1 * -215.6, 1e-4);
  EXPECT_NEAR(v[2], 0.001 * 88.0 * 88.0, 1e-4);
}

TEST(AdamUpdateTest, TwoStepsMatchTheFormulaEvaluatedInDouble) {
  const double lr = 0.01, b1 = 0.8, b2 = 0.99, eps = 1e-6;
  const std::vector<double> g1 = {0.3, -1.2, 2e-3}, g2 = {-0.1, -0.9, 5e-3};
  std::vector<float> p = {0.2f, 0.4f, -0.6f}, m(3, 0.0f), v(3, 0.0f);
  std::vector<float> g1f(g1.begin(), g1.end()), g2f(g2.begin(), g2.end());
  const AdamStepConstants c{.learning_rate = lr, .beta1 = b1, .beta2 = b2, .epsilon = eps};
  AdamUpdate(c, 1, 3, g1f.data(), m.data(), v.data(), p.data());
  AdamUpdate(c, 2, 3, g2f.data(), m.data(), v.data(), p.data());
  const double p0[3] = {0.2f, 0.4f, -0.6f};
  for (int i = 0; i < 3; ++i) {
    double pd = p0[i], md = 0, vd = 0;
    const double gs[2] = {g1f[i], g2f[i]};
    for (int t = 1; t <= 2; ++t) {
      md = b1 * md + (1 - b1) * gs[t - 1];
      vd = b2 * vd + (1 - b2) * gs[t - 1] * gs[t - 1];
      const double m_hat = md / (1 - std::pow(b1, t)), v_hat = vd / (1 - std::pow(b2, t));
      pd -= lr * m_hat / (std::sqrt(v_hat) + eps);
    }
    EXPECT_NEAR(p[i], pd, 2e-7) << i;
    EXPECT_NEAR(m[i], md, 1e-7) << i;
    EXPECT_NEAR(v[i], vd, 1e-8) << i;
  }
}

}  // namespace
}  // namespace ssli::solver
