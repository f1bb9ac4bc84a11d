// NaN injection into the real training objective: a scene whose input
// holds a NaN makes its batch's evaluation fail; the solver rejects that
// step (parameters and moments unchanged, counted, reported) and stops
// with the reason after max_consecutive_nonfinite rejections in a row; the
// weights never become NaN, in the objective, the solver and the trainer.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/adam_solver.h"
#include "solver/checkpoint.h"
#include "study/run_report.h"
#include "tests/solver/net_test_util.h"

namespace ssli::solver {
namespace {

class NetNonFiniteTest : public test::LabeledSamplesTest {
 protected:
  // The labeled samples with a NaN in one past displacement of record `bad`.
  std::string PoisonedCache(int bad) {
    const std::string path = dir_ + "/poisoned.cache";
    io::DatasetCacheWriter writer;
    std::string error;
    EXPECT_TRUE(writer.Open(path, "{\"labels\":1}", &error)) << error;
    for (int i = 0; i < cache_.size(); ++i) {
      io::CachedScene scene;
      EXPECT_TRUE(cache_.Read(i, &scene, &error)) << error;
      if (i == bad) scene.tensors.past(1, 7) = std::numeric_limits<float>::quiet_NaN();
      EXPECT_TRUE(writer.Append(scene, &error)) << error;
    }
    EXPECT_TRUE(writer.Finish(&error)) << error;
    return path;
  }
};

bool AllFinite(const std::vector<float>& v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

TEST_F(NetNonFiniteTest, ABatchWithANanInputFailsItsEvaluation) {
  const std::string path = PoisonedCache(2);
  io::DatasetCacheReader poisoned;
  std::string error;
  ASSERT_TRUE(poisoned.Open(path, &error)) << error;
  test::NetUnderTest t(test::VariantConfig("baseline", "all"), &poisoned, 1);
  std::vector<float> gradient(t.objective->NumParameters(), 0.5f);
  ObjectiveEvaluation ev;
  EXPECT_FALSE(
      t.objective->Evaluate(std::vector<int64_t>{0, 2}, t.params.values(), &ev, gradient.data()));
  EXPECT_TRUE(t.objective->data_error().empty());  // a numeric failure, not a data error
  EXPECT_FALSE(
      t.objective->Evaluate(std::vector<int64_t>{2}, t.params.values(), &ev, gradient.data()));
  EXPECT_TRUE(
      t.objective->Evaluate(std::vector<int64_t>{0, 1}, t.params.values(), &ev, gradient.data()));
  EXPECT_TRUE(AllFinite(gradient));
  // A NaN weight fails every batch.
  std::vector<float> params = t.Values();
  params[params.size() / 2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(
      t.objective->Evaluate(std::vector<int64_t>{0, 1}, params.data(), &ev, gradient.data()));
}

TEST_F(NetNonFiniteTest, TheSolverRejectsTheStepAndKeepsGoing) {
  const std::string path = PoisonedCache(3);
  io::DatasetCacheReader poisoned;
  std::string error;
  ASSERT_TRUE(poisoned.Open(path, &error)) << error;
  test::NetUnderTest t(test::VariantConfig("baseline", "rg"), &poisoned, 2);
  AdamOptions options;
  options.batch_size = 1;
  options.shuffle = false;  // scene 3 is step 4
  options.max_epochs = 1;
  AdamState state;
  TrainingSummary summary;
  std::vector<float> params = t.Values();
  SolveAdam(options, t.objective.get(), params.data(), &state, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kCompleted) << summary.message;
  ASSERT_EQ(summary.records.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(summary.records[i].accepted, i != 3) << i;
  EXPECT_EQ(summary.num_rejected, 1);
  EXPECT_EQ(state.total_nonfinite, 1);
  EXPECT_EQ(summary.records[3].adam_step, summary.records[2].adam_step);
  EXPECT_TRUE(AllFinite(params));
  EXPECT_TRUE(AllFinite(state.first_moment));
  EXPECT_TRUE(AllFinite(state.second_moment));
}

TEST_F(NetNonFiniteTest, RepeatedNonFiniteStepsEndTheRunWithTheReason) {
  const std::string path = PoisonedCache(0);
  io::DatasetCacheReader poisoned;
  std::string error;
  ASSERT_TRUE(poisoned.Open(path, &error)) << error;
  test::NetUnderTest t(test::VariantConfig("baseline", "none"), &poisoned, 3);
  AdamOptions options;
  options.batch_size = 5;  // every batch holds the poisoned scene
  options.max_epochs = 10;
  options.max_consecutive_nonfinite = 3;
  AdamState state;
  TrainingSummary summary;
  std::vector<float> params = t.Values();
  SolveAdam(options, t.objective.get(), params.data(), &state, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kFailure);
  EXPECT_NE(summary.message.find("3 consecutive non-finite"), std::string::npos) << summary.message;
  EXPECT_EQ(summary.records.size(), 3u);
  EXPECT_EQ(params, t.Values());  // never updated
}

TEST_F(NetNonFiniteTest, TheTrainerRejectsACacheHoldingANan) {
  const std::string path = PoisonedCache(4);
  NetTrainingResult result;
  std::string error;
  EXPECT_FALSE(TrainNetwork(test::QuickTraining(path, dir_ + "/run"), &result, &error));
  EXPECT_NE(error.find("record 4 ('4791'): non-finite value in its past tensor"), std::string::npos)
      << error;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/run"));
}

TEST_F(NetNonFiniteTest, ADivergingRunStopsWithTheReasonAndFiniteWeights) {
  // A learning rate of 1e30 makes the first step's weights ~1e30: every
  // later forward pass overflows.
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run", "rg");
  o.adam.batch_size = 5;
  o.adam.learning_rate = 1e30;
  o.adam.max_epochs = 20;
  o.adam.max_consecutive_nonfinite = 3;
  NetTrainingResult result;
  std::string error;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  EXPECT_EQ(result.summary.termination_type, TerminationType::kFailure);
  EXPECT_FALSE(result.summary.IsSolutionUsable());
  EXPECT_NE(result.summary.message.find("3 consecutive non-finite"), std::string::npos)
      << result.summary.message;
  ASSERT_EQ(result.summary.records.size(), 4u);
  EXPECT_TRUE(result.summary.records[0].accepted);
  Checkpoint last;
  ASSERT_TRUE(ReadCheckpoint(dir_ + "/run/last.ckpt", "", &last, &error)) << error;
  EXPECT_TRUE(AllFinite(last.parameters));
  EXPECT_EQ(last.state.total_nonfinite, 3);
  EXPECT_EQ(last.state.adam_step, 1);
  study::RunReport report;
  ASSERT_TRUE(study::MakeRunReport(dir_ + "/run", false, &report, &error)) << error;
  EXPECT_NE(report.text.find("FAILURE"), std::string::npos) << report.text;
  EXPECT_NE(report.text.find("(1 accepted, 3 rejected)"), std::string::npos) << report.text;
}

}  // namespace
}  // namespace ssli::solver
