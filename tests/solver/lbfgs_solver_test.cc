#include "solver/lbfgs_solver.h"

#include <cmath>
#include <numeric>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/solver/toy_objectives.h"

namespace ssli::solver {
namespace {

using test::LinearRegressionObjective;
using test::NonFiniteInjector;
using test::RosenbrockObjective;
using ::testing::HasSubstr;

TEST(LbfgsSolverTest, RosenbrockReachesItsMinimum) {
  RosenbrockObjective objective;
  LbfgsOptions options;
  options.ceres.max_num_iterations = 200;
  std::vector<float> p = {-1.2f, 1.0f};
  const std::vector<int64_t> samples = {0};
  LbfgsSummary summary;
  SolveLbfgs(options, &objective, samples, p.data(), &summary);
  EXPECT_TRUE(summary.training.IsSolutionUsable()) << summary.training.message;
  EXPECT_NEAR(p[0], 1.0, 1e-3);
  EXPECT_NEAR(p[1], 1.0, 2e-3);
  EXPECT_LT(summary.ceres.final_cost, 1e-6);
  // f at the float start (-1.2f, 1): a = (1 - x)^2 ~ 4.84, b = 100 (1 - x^2)^2 ~ 19.36.
  const double x0 = -1.2f, a0 = (1 - x0) * (1 - x0), b0 = 100 * (1 - x0 * x0) * (1 - x0 * x0);
  EXPECT_DOUBLE_EQ(summary.ceres.initial_cost, a0 + b0);
  // One record per Ceres iteration, the first the starting point, with the
  // terms of the evaluation at that point.
  const auto& records = summary.training.records;
  ASSERT_GE(records.size(), 10u);
  EXPECT_EQ(records.front().iteration, 0);
  EXPECT_DOUBLE_EQ(records.front().terms[0], a0);
  EXPECT_DOUBLE_EQ(records.front().terms[1], b0);
  for (const IterationRecord& r : records) {
    if (!r.accepted) continue;
    EXPECT_NEAR(r.terms[0] + r.terms[1], r.loss, 1e-9 + 1e-9 * r.loss) << r.iteration;
  }
  const std::string report = summary.FullReport();
  EXPECT_THAT(report, HasSubstr("ssli training report (lbfgs)"));
  EXPECT_THAT(report, HasSubstr("Ceres GradientProblemSolver report"));
  EXPECT_THAT(report, HasSubstr(summary.ceres.FullReport()));
  EXPECT_THAT(report, HasSubstr("a_term"));
}

TEST(LbfgsSolverTest, LeastSquaresReachesTheKnownOptimum) {
  LinearRegressionObjective objective(50, 4);
  std::vector<int64_t> samples(50);
  std::iota(samples.begin(), samples.end(), 0);
  LbfgsOptions options;
  std::vector<float> p(4, 0.0f);
  LbfgsSummary summary;
  SolveLbfgs(options, &objective, samples, p.data(), &summary);
  EXPECT_TRUE(summary.training.IsSolutionUsable()) << summary.training.message;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], LinearRegressionObjective::kWeights[k], 1e-4);
  EXPECT_NEAR(p[3], LinearRegressionObjective::kBias, 1e-4);
  for (const auto& batch : objective.batches()) EXPECT_EQ(batch, samples);  // the fixed batch
  EXPECT_EQ(summary.training.block_names, (std::vector<std::string>{"weights", "bias"}));
}

TEST(LbfgsSolverTest, NonFiniteTrialPointsAreRejectedAndTheSolveRecovers) {
  LinearRegressionObjective inner(30, 4);
  NonFiniteInjector objective(&inner);
  objective.nan_loss_calls = {2, 3};
  objective.inf_gradient_calls = {5};
  std::vector<int64_t> samples(30);
  std::iota(samples.begin(), samples.end(), 0);
  std::vector<float> p(4, 0.0f);
  LbfgsSummary summary;
  SolveLbfgs(LbfgsOptions(), &objective, samples, p.data(), &summary);
  EXPECT_TRUE(summary.training.IsSolutionUsable()) << summary.training.message;
  for (float v : p) EXPECT_TRUE(std::isfinite(v));
  EXPECT_NEAR(p[0], LinearRegressionObjective::kWeights[0], 1e-3);
}

TEST(LbfgsSolverTest, InvalidOptionsAndBatchesFail) {
  RosenbrockObjective objective;
  std::vector<float> p = {0.0f, 0.0f};
  LbfgsSummary summary;
  LbfgsOptions options;
  options.ceres.line_search_direction_type = ceres::STEEPEST_DESCENT;
  SolveLbfgs(options, &objective, std::vector<int64_t>{0}, p.data(), &summary);
  EXPECT_EQ(summary.training.termination_type, TerminationType::kFailure);
  EXPECT_THAT(summary.training.message, HasSubstr("must be LBFGS or BFGS"));
  SolveLbfgs(LbfgsOptions(), &objective, std::vector<int64_t>{}, p.data(), &summary);
  EXPECT_THAT(summary.training.message, HasSubstr("empty batch"));
  SolveLbfgs(LbfgsOptions(), &objective, std::vector<int64_t>{3}, p.data(), &summary);
  EXPECT_THAT(summary.training.message, HasSubstr("sample 3 outside [0, 1)"));
  EXPECT_EQ(p[0], 0.0f);
}

TEST(LbfgsSolverTest, CallbackCanStopTheSolve) {
  struct StopAtThree : IterationCallback {
    CallbackReturnType operator()(const IterationContext& c) override {
      EXPECT_EQ(c.state, nullptr);
      EXPECT_EQ(c.num_parameters, 2);
      if (c.record.iteration < 3) return CallbackReturnType::kContinue;
      *c.message = "enough";
      return CallbackReturnType::kTerminate;
    }
  } stop;
  RosenbrockObjective objective;
  LbfgsOptions options;
  options.callbacks = {&stop};
  std::vector<float> p = {-1.2f, 1.0f};
  LbfgsSummary summary;
  SolveLbfgs(options, &objective, std::vector<int64_t>{0}, p.data(), &summary);
  EXPECT_EQ(summary.training.termination_type, TerminationType::kUserSuccess);
  EXPECT_THAT(summary.training.message, HasSubstr("enough"));
  EXPECT_EQ(summary.training.records.size(), 4u);  // iterations 0..3
}

}  // namespace
}  // namespace ssli::solver
