#include "solver/checkpoint.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "solver/adam_solver.h"
#include "solver/checkpoint_callback.h"
#include "tests/solver/test_dir.h"
#include "tests/solver/toy_objectives.h"

namespace ssli::solver {
namespace {

using test::LinearRegressionObjective;
using test::TestDir;
using ::testing::HasSubstr;

bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

Checkpoint SampleCheckpoint() {
  Checkpoint c;
  c.architecture = "toy:4";
  c.options_json = AdamOptionsToJson(AdamOptions());
  c.best_score = 0.125;
  c.parameters = {1.5f, -0.0f, 3e-38f, std::nanf("")};  // stored bit for bit
  AdamState& s = c.state;
  s.initialized = true;
  s.first_moment = {0.1f, 0.2f, 0.3f, 0.4f};
  s.second_moment = {1e-9f, 2e-9f, 3e-9f, 4e-9f};
  s.iteration = 17;
  s.adam_step = 15;
  s.epoch = 3;
  s.batch_in_epoch = 2;
  s.order = {4, 2, 0, 3, 1};
  s.rng = {1, 2, 3, 0xffffffffffffffffULL};
  s.consecutive_nonfinite = 1;
  s.total_nonfinite = 2;
  s.epoch_loss_sum = 0.75;
  s.epoch_accepted = 2;
  return c;
}

TEST(CheckpointTest, RoundTripIsExact) {
  const std::string path = TestDir() + "/c.ckpt";
  const Checkpoint c = SampleCheckpoint();
  std::string error;
  ASSERT_TRUE(WriteCheckpoint(path, c, &error)) << error;
  Checkpoint back;
  ASSERT_TRUE(ReadCheckpoint(path, "toy:4", &back, &error)) << error;
  EXPECT_EQ(back.architecture, c.architecture);
  EXPECT_EQ(back.options_json, c.options_json);
  EXPECT_EQ(back.best_score, c.best_score);
  EXPECT_TRUE(SameBits(back.parameters, c.parameters));
  EXPECT_TRUE(SameBits(back.state.first_moment, c.state.first_moment));
  EXPECT_TRUE(SameBits(back.state.second_moment, c.state.second_moment));
  EXPECT_EQ(back.state.initialized, true);
  EXPECT_EQ(back.state.iteration, 17);
  EXPECT_EQ(back.state.adam_step, 15);
  EXPECT_EQ(back.state.epoch, 3);
  EXPECT_EQ(back.state.batch_in_epoch, 2);
  EXPECT_EQ(back.state.order, c.state.order);
  EXPECT_EQ(back.state.rng, c.state.rng);
  EXPECT_EQ(back.state.consecutive_nonfinite, 1);
  EXPECT_EQ(back.state.total_nonfinite, 2);
  EXPECT_EQ(back.state.epoch_loss_sum, 0.75);
  EXPECT_EQ(back.state.epoch_accepted, 2);
  // An empty expected architecture accepts any.
  EXPECT_TRUE(ReadCheckpoint(path, "", &back, &error)) << error;
}

class CheckpointDamageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = TestDir() + "/c.ckpt";
    std::string error;
    ASSERT_TRUE(WriteCheckpoint(path_, SampleCheckpoint(), &error)) << error;
    ASSERT_TRUE(io::ReadFileToString(path_, &bytes_, &error)) << error;
  }
  // Writes `bytes` over the checkpoint and returns ReadCheckpoint's error.
  std::string ReadError(const std::string& bytes, const std::string& architecture = "toy:4") {
    std::string error;
    EXPECT_TRUE(io::WriteFileAtomically(path_, bytes, &error)) << error;
    Checkpoint c;
    EXPECT_FALSE(ReadCheckpoint(path_, architecture, &c, &error));
    return error;
  }
  std::string path_, bytes_;
};

TEST_F(CheckpointDamageTest, CorruptedByteFailsTheChecksum) {
  std::string bytes = bytes_;
  bytes[bytes.size() / 2] ^= 0x10;
  EXPECT_EQ(ReadError(bytes), path_ + ": checkpoint checksum mismatch (corrupted file)");
}

TEST_F(CheckpointDamageTest, TruncatedFileSaysSo) {
  EXPECT_THAT(ReadError(bytes_.substr(0, bytes_.size() - 10)),
              HasSubstr(": checkpoint is truncated: header says"));
  EXPECT_THAT(ReadError(bytes_.substr(0, 12)), HasSubstr("truncated checkpoint header (12 bytes)"));
  EXPECT_THAT(ReadError(bytes_ + "extra"), HasSubstr("checkpoint is too long"));
}

TEST_F(CheckpointDamageTest, ForeignFileAndVersionAreRejected) {
  EXPECT_EQ(ReadError("step,loss\n1,2\n"), path_ + ": not an ssli checkpoint (bad magic)");
  EXPECT_EQ(ReadError("SSL"), path_ + ": not an ssli checkpoint (bad magic)");
  std::string bytes = bytes_;
  bytes[8] = 2;  // version field
  EXPECT_THAT(ReadError(bytes), HasSubstr("checkpoint format version 2 is not supported"));
}

TEST_F(CheckpointDamageTest, OtherArchitectureIsRejectedNamingBoth) {
  EXPECT_EQ(ReadError(bytes_, "ssli_net:actor_net:94000|2108073"),
            path_ +
                ": checkpoint is for architecture 'toy:4', not this model's "
                "'ssli_net:actor_net:94000|2108073'");
}

TEST(CheckpointTest, MissingFileNamesThePath) {
  Checkpoint c;
  std::string error;
  EXPECT_FALSE(ReadCheckpoint("/nonexistent/last.ckpt", "", &c, &error));
  EXPECT_THAT(error, HasSubstr("/nonexistent/last.ckpt"));
  EXPECT_FALSE(WriteCheckpoint("/nonexistent/dir/last.ckpt", SampleCheckpoint(), &error));
  EXPECT_THAT(error, HasSubstr("/nonexistent/dir/last.ckpt"));
}

CheckpointCallbackOptions ToyCheckpointOptions(const std::string& dir,
                                               int64_t every_n_iterations = 0) {
  CheckpointCallbackOptions o;
  o.directory = dir;
  o.architecture = "toy:4";
  o.options_json = "{}";
  o.every_n_iterations = every_n_iterations;
  return o;
}

// Options of the resume tests: 23 samples in batches of 5 (5 per epoch, the
// last partial), shuffled, with a learning-rate decay at iteration 25.
AdamOptions ResumeOptions(int64_t max_iterations) {
  AdamOptions o;
  o.learning_rate = 0.05;
  o.decayed_learning_rate = 0.005;
  o.decay_at_iteration = 25;
  o.batch_size = 5;
  o.max_epochs = 100;
  o.max_iterations = max_iterations;
  o.seed = 42;
  return o;
}

// Train 40 iterations straight, and `split` iterations + checkpoint (by the
// callback) + load + the rest: the same floats, moments and counters.
void CheckResumeIsBitExact(int64_t split) {
  const std::string dir = TestDir();
  const std::vector<float> start = {0.3f, -0.2f, 0.1f, 0.0f};

  LinearRegressionObjective straight_objective(23, 9);
  std::vector<float> straight = start;
  AdamState straight_state;
  TrainingSummary straight_summary;
  SolveAdam(ResumeOptions(40), &straight_objective, straight.data(), &straight_state,
            &straight_summary);
  ASSERT_EQ(straight_summary.records.size(), 40u) << straight_summary.message;

  LinearRegressionObjective first_objective(23, 9);
  CheckpointCallback checkpoints(ToyCheckpointOptions(dir, split));
  AdamOptions first_options = ResumeOptions(split);
  first_options.callbacks = {&checkpoints};
  std::vector<float> first = start;
  AdamState first_state;
  TrainingSummary first_summary;
  SolveAdam(first_options, &first_objective, first.data(), &first_state, &first_summary);
  ASSERT_EQ(first_summary.termination_type, TerminationType::kCompleted) << first_summary.message;

  // A new process would start here: fresh objective, parameters from disk.
  Checkpoint loaded;
  std::string error;
  ASSERT_TRUE(ReadCheckpoint(CheckpointCallback::LastPath(dir), "toy:4", &loaded, &error)) << error;
  ASSERT_EQ(loaded.state.iteration, split);
  LinearRegressionObjective second_objective(23, 9);
  std::vector<float> resumed = loaded.parameters;
  AdamState resumed_state = loaded.state;
  TrainingSummary resumed_summary;
  SolveAdam(ResumeOptions(40), &second_objective, resumed.data(), &resumed_state, &resumed_summary);
  ASSERT_EQ(resumed_summary.records.size(), static_cast<size_t>(40 - split));
  EXPECT_EQ(resumed_summary.first_iteration, split);

  EXPECT_TRUE(SameBits(resumed, straight));
  EXPECT_TRUE(SameBits(resumed_state.first_moment, straight_state.first_moment));
  EXPECT_TRUE(SameBits(resumed_state.second_moment, straight_state.second_moment));
  EXPECT_EQ(resumed_state.rng, straight_state.rng);
  EXPECT_EQ(resumed_state.order, straight_state.order);
  EXPECT_EQ(resumed_state.epoch, straight_state.epoch);
  EXPECT_EQ(resumed_state.adam_step, straight_state.adam_step);
  for (int64_t i = split; i < 40; ++i) {
    const IterationRecord& a = straight_summary.records[i];
    const IterationRecord& b = resumed_summary.records[i - split];
    EXPECT_EQ(a.iteration, b.iteration);
    EXPECT_EQ(std::memcmp(&a.loss, &b.loss, sizeof(double)), 0) << i;
    EXPECT_EQ(a.learning_rate, b.learning_rate) << i;
  }
  // The parameters did move after the split (the test is not vacuous).
  EXPECT_FALSE(SameBits(loaded.parameters, straight));
}

TEST(CheckpointResumeTest, MidEpochResumeReproducesTheUninterruptedRunBitForBit) {
  CheckResumeIsBitExact(17);  // epoch 3, batch 2
}

TEST(CheckpointResumeTest, EpochBoundaryResumeReproducesTheUninterruptedRunBitForBit) {
  CheckResumeIsBitExact(20);  // right after epoch 3's last batch
}

TEST(CheckpointCallbackTest, KeepsLastEveryEpochAndBestOnImprovement) {
  const std::string dir = TestDir();
  LinearRegressionObjective objective(10, 2);
  // Epoch scores 3, 1, 2: best.ckpt must hold the end of epoch 1.
  const double scores[] = {3, 1, 2};
  CheckpointCallback checkpoints(ToyCheckpointOptions(dir),
                                 [&scores](const IterationContext& c, double* score, std::string*) {
                                   *score = scores[c.record.epoch];
                                   return true;
                                 });
  AdamOptions options;
  options.batch_size = 5;
  options.max_epochs = 3;
  options.callbacks = {&checkpoints};
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  ASSERT_EQ(summary.termination_type, TerminationType::kCompleted) << summary.message;
  Checkpoint last, best;
  std::string error;
  ASSERT_TRUE(ReadCheckpoint(CheckpointCallback::LastPath(dir), "toy:4", &last, &error)) << error;
  ASSERT_TRUE(ReadCheckpoint(CheckpointCallback::BestPath(dir), "toy:4", &best, &error)) << error;
  EXPECT_EQ(last.state.iteration, 6);
  EXPECT_TRUE(SameBits(last.parameters, p));
  EXPECT_EQ(best.state.iteration, 4);  // end of epoch 1
  EXPECT_EQ(best.best_score, 1.0);
  EXPECT_EQ(last.best_score, 1.0);
  EXPECT_EQ(checkpoints.best_score(), 1.0);
}

TEST(CheckpointCallbackTest, DefaultScoreIsTheEpochMeanTrainingLoss) {
  const std::string dir = TestDir();
  LinearRegressionObjective objective(10, 2);
  CheckpointCallback checkpoints(ToyCheckpointOptions(dir));
  AdamOptions options;
  options.batch_size = 5;
  options.max_epochs = 1;
  options.callbacks = {&checkpoints};
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  ASSERT_EQ(summary.records.size(), 2u);
  EXPECT_DOUBLE_EQ(checkpoints.best_score(),
                   0.5 * (summary.records[0].loss + summary.records[1].loss));
}

TEST(CheckpointCallbackTest, UnwritableDirectoryAbortsTheRunWithTheReason) {
  LinearRegressionObjective objective(10, 2);
  CheckpointCallback checkpoints(ToyCheckpointOptions("/nonexistent/run"));
  AdamOptions options;
  options.batch_size = 5;
  options.max_epochs = 4;
  options.callbacks = {&checkpoints};
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kUserFailure);
  EXPECT_THAT(summary.message, HasSubstr("cannot write checkpoint: /nonexistent/run/last.ckpt"));
  EXPECT_EQ(summary.records.size(), 2u);
}

}  // namespace
}  // namespace ssli::solver
