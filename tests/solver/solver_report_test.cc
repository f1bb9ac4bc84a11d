#include "solver/solver_report.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "solver/adam_solver.h"
#include "tests/solver/test_dir.h"
#include "tests/solver/toy_objectives.h"

namespace ssli::solver {
namespace {

using test::LinearRegressionObjective;
using test::TestDir;
using ::testing::HasSubstr;

TEST(SolverReportTest, WritesTheAdamReportThenTheLbfgsReport) {
  const std::string path = TestDir() + "/solver_report.txt";
  LinearRegressionObjective objective(20, 1);
  AdamOptions options;
  options.batch_size = 4;
  options.max_epochs = 2;
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary adam;
  SolveAdam(options, &objective, p.data(), &state, &adam);
  std::vector<int64_t> all(20);
  for (int i = 0; i < 20; ++i) all[i] = i;
  LbfgsSummary lbfgs;
  SolveLbfgs(LbfgsOptions(), &objective, all, p.data(), &lbfgs);

  std::string error;
  ASSERT_TRUE(WriteSolverReport(path, &adam, &lbfgs, &error)) << error;
  std::string text;
  ASSERT_TRUE(io::ReadFileToString(path, &text, &error)) << error;
  EXPECT_EQ(text, adam.FullReport() + "\n\n" + lbfgs.FullReport());
  const size_t adam_at = text.find("ssli training report (adam)");
  const size_t lbfgs_at = text.find("ssli training report (lbfgs)");
  ASSERT_NE(adam_at, std::string::npos);
  ASSERT_NE(lbfgs_at, std::string::npos);
  EXPECT_LT(adam_at, lbfgs_at);
  EXPECT_THAT(text, HasSubstr("Reason:      completed 2 epochs (10 iterations)"));
  EXPECT_THAT(text, HasSubstr("Ceres GradientProblemSolver report"));

  ASSERT_TRUE(WriteSolverReport(path, &adam, nullptr, &error)) << error;
  ASSERT_TRUE(io::ReadFileToString(path, &text, &error)) << error;
  EXPECT_EQ(text, adam.FullReport());
  EXPECT_FALSE(WriteSolverReport("/nonexistent/solver_report.txt", &adam, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("/nonexistent/solver_report.txt"));
}

}  // namespace
}  // namespace ssli::solver
