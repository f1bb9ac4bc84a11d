// The trainer's validation metrics (solver/target_metrics.h) on forecasts
// built by hand, with every expected value worked out from the geometry:
// straight ground truth x = 1..30, y = 0, and modes offset from it.
#include "solver/target_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace ssli::solver {
namespace {

// A target with ground truth (t + 1, 0) at future step t + 1, valid for the
// first `valid_steps` steps.
PredictedActor Target(int valid_steps) {
  PredictedActor a;
  for (int t = 0; t < kFutureSteps; ++t) {
    a.truth[t] = Eigen::Vector2d(t + 1.0, 0.0);
    a.truth_valid[t] = t < valid_steps;
  }
  return a;
}

// Adds a mode equal to the truth plus offset(t).
void AddMode(PredictedActor* a, double probability,
             const std::function<Eigen::Vector2d(int)>& offset) {
  CityTrajectory mode;
  for (int t = 0; t < kFutureSteps; ++t) mode[t] = a->truth[t] + offset(t);
  a->modes.push_back(mode);
  a->probabilities.push_back(probability);
}

Eigen::Vector2d Constant(double dx, double dy) { return Eigen::Vector2d(dx, dy); }

ScenePrediction SceneOf(const PredictedActor& target) {
  ScenePrediction s;
  s.actors = {target};
  return s;
}

TEST(TargetMetricsTest, MinDisplacementIsThatOfTheModeWithTheSmallestFde) {
  PredictedActor a = Target(kFutureSteps);
  AddMode(&a, 0.5, [](int) { return Constant(0, 3); });                // FDE 3, ADE 3
  AddMode(&a, 0.2, [](int) { return Constant(1.5, 0); });              // FDE 1.5, ADE 1.5
  AddMode(&a, 0.3, [](int t) { return Constant(0, 0.1 * (t + 1)); });  // FDE 3, ADE 1.55
  double ade, fde;
  ASSERT_TRUE(ActorMinDisplacement(a, 6, &ade, &fde));
  EXPECT_DOUBLE_EQ(fde, 1.5);
  EXPECT_DOUBLE_EQ(ade, 1.5);
  // K = 1: the most probable mode (0).
  ASSERT_TRUE(ActorMinDisplacement(a, 1, &ade, &fde));
  EXPECT_DOUBLE_EQ(fde, 3.0);
  EXPECT_DOUBLE_EQ(ade, 3.0);
  // K = 2: modes 0 and 2 (probabilities 0.5, 0.3); equal FDE 3, mode 0 is
  // first in probability order.
  ASSERT_TRUE(ActorMinDisplacement(a, 2, &ade, &fde));
  EXPECT_DOUBLE_EQ(fde, 3.0);
  EXPECT_DOUBLE_EQ(ade, 3.0);
}

TEST(TargetMetricsTest, TiesGoToTheMoreProbableModeAndTheAdeIsItsOwn) {
  for (const bool constant_first : {true, false}) {
    PredictedActor a = Target(kFutureSteps);
    // Both end 1 m off: constant offset (ADE 1) and a growing one (ADE 15.5 / 30).
    AddMode(&a, constant_first ? 0.6 : 0.4, [](int) { return Constant(0, 1.0); });
    AddMode(&a, constant_first ? 0.4 : 0.6, [](int t) { return Constant(0, (t + 1) / 30.0); });
    double ade, fde;
    ASSERT_TRUE(ActorMinDisplacement(a, 6, &ade, &fde));
    EXPECT_DOUBLE_EQ(fde, 1.0);
    EXPECT_NEAR(ade, constant_first ? 1.0 : 15.5 / 30.0, 1e-12);
  }
}

TEST(TargetMetricsTest, MissingFutureStepsEndTheTrajectoryEarly) {
  PredictedActor a = Target(20);                                              // steps 1..20 valid
  AddMode(&a, 0.3, [](int t) { return Constant(0, t < 20 ? 1.0 : 100.0); });  // FDE 1 at step 20
  AddMode(&a, 0.7, [](int) { return Constant(0, 2.5); });
  double ade, fde;
  ASSERT_TRUE(ActorMinDisplacement(a, 6, &ade, &fde));
  EXPECT_DOUBLE_EQ(fde, 1.0);
  EXPECT_DOUBLE_EQ(ade, 1.0);  // over the 20 valid steps only
  EXPECT_FALSE(ActorMinDisplacement(Target(0), 6, &ade, &fde));
}

TEST(TargetMetricsTest, MeansOverTargetsWithAStrictMissThreshold) {
  TargetMetricsAccumulator acc;
  PredictedActor a = Target(kFutureSteps);  // minFDE 1.5, minADE 1.5, minFDE_1 3
  AddMode(&a, 0.5, [](int) { return Constant(0, 3); });
  AddMode(&a, 0.2, [](int) { return Constant(1.5, 0); });
  acc.Add(SceneOf(a));
  PredictedActor b = Target(kFutureSteps);  // exactly 2.0 m: not a miss
  AddMode(&b, 1.0, [](int) { return Constant(0, 2.0); });
  acc.Add(SceneOf(b));
  PredictedActor c = Target(kFutureSteps);  // 2.5 m: a miss
  AddMode(&c, 1.0, [](int) { return Constant(2.5, 0); });
  acc.Add(SceneOf(c));
  acc.Add(SceneOf(Target(0)));  // no ground truth: skipped
  acc.Add(ScenePrediction());   // no actors: skipped
  const TargetMetrics m = acc.Result();
  EXPECT_EQ(m.count, 3);
  EXPECT_EQ(m.non_finite, 0);
  EXPECT_DOUBLE_EQ(m.min_fde_6, (1.5 + 2.0 + 2.5) / 3);
  EXPECT_DOUBLE_EQ(m.min_ade_6, (1.5 + 2.0 + 2.5) / 3);
  EXPECT_DOUBLE_EQ(m.miss_rate_6, 1.0 / 3);
  EXPECT_DOUBLE_EQ(m.min_fde_1, (3.0 + 2.0 + 2.5) / 3);
  EXPECT_EQ(m.ToString(),
            "minFDE_6 2.000 m  MR_6 33.3 %  minADE_6 2.000 m  minFDE_1 2.500 m  (3 targets)");
}

TEST(TargetMetricsTest, NonFiniteForecastsMakeTheMeansNan) {
  TargetMetricsAccumulator acc;
  PredictedActor a = Target(kFutureSteps);
  AddMode(&a, 1.0, [](int) { return Constant(0, 1.0); });
  acc.Add(SceneOf(a));
  ScenePrediction bad = SceneOf(a);
  bad.finite = false;
  acc.Add(bad);
  const TargetMetrics m = acc.Result();
  EXPECT_EQ(m.count, 2);
  EXPECT_EQ(m.non_finite, 1);
  EXPECT_TRUE(std::isnan(m.min_fde_6));
  EXPECT_TRUE(std::isnan(m.miss_rate_6));
  EXPECT_NE(m.ToString().find("(2 targets, 1 non-finite)"), std::string::npos) << m.ToString();
  EXPECT_EQ(TargetMetricsAccumulator().Result().count, 0);
  EXPECT_TRUE(std::isnan(TargetMetricsAccumulator().Result().min_fde_6));
}

}  // namespace
}  // namespace ssli::solver
