// Resume bit-exactness with the real network objective through the trainer
// (solver/net_trainer.h): N steps in one go versus N/2 steps, stop, --resume
// to N, give bit-identical weights, Adam state, best checkpoint and training
// log (same seed, same threads). The stop falls mid-epoch, so the resumed
// run continues an epoch's sample order from the checkpoint.
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "solver/checkpoint.h"
#include "solver/net_architecture.h"
#include "tests/solver/net_test_util.h"

namespace ssli::solver {
namespace {

class NetResumeTest : public test::LabeledSamplesTest {};

Checkpoint Read(const std::string& path) {
  Checkpoint c;
  std::string error;
  EXPECT_TRUE(ReadCheckpoint(path, "", &c, &error)) << error;
  return c;
}

std::vector<nlohmann::json> LogRecords(const std::string& path) {
  std::vector<nlohmann::json> records;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("time");  // wall-clock times differ between runs
    records.push_back(j);
  }
  return records;
}

bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST_F(NetResumeTest, StoppedAndResumedRunMatchesTheUninterruptedOneBitForBit) {
  constexpr int kSteps = 8;  // batches of 2 of 5 scenes: 3 per epoch; step 4 is mid-epoch 1
  std::string error;
  NetTrainingResult result;

  NetTrainingOptions straight = test::QuickTraining(cache_path_, dir_ + "/straight");
  straight.adam.max_iterations = kSteps;
  ASSERT_TRUE(TrainNetwork(straight, &result, &error)) << error;
  ASSERT_EQ(result.summary.termination_type, TerminationType::kCompleted) << result.summary.message;
  ASSERT_EQ(result.summary.records.size(), static_cast<size_t>(kSteps));

  NetTrainingOptions first_half = test::QuickTraining(cache_path_, dir_ + "/resumed");
  first_half.adam.max_iterations = kSteps / 2;
  ASSERT_TRUE(TrainNetwork(first_half, &result, &error)) << error;
  ASSERT_EQ(result.summary.records.size(), static_cast<size_t>(kSteps / 2));
  EXPECT_FALSE(result.summary.records.back().end_of_epoch);
  const Checkpoint middle = Read(dir_ + "/resumed/last.ckpt");
  EXPECT_EQ(middle.state.iteration, kSteps / 2);
  NetTrainingOptions second_half = first_half;
  second_half.adam.max_iterations = kSteps;
  second_half.resume = true;
  ASSERT_TRUE(TrainNetwork(second_half, &result, &error)) << error;
  ASSERT_EQ(result.summary.termination_type, TerminationType::kCompleted) << result.summary.message;
  EXPECT_EQ(result.summary.first_iteration, kSteps / 2);
  EXPECT_EQ(result.summary.records.size(), static_cast<size_t>(kSteps / 2));

  const Checkpoint a = Read(dir_ + "/straight/last.ckpt");
  const Checkpoint b = Read(dir_ + "/resumed/last.ckpt");
  EXPECT_TRUE(SameBits(a.parameters, b.parameters));
  EXPECT_TRUE(SameBits(a.state.first_moment, b.state.first_moment));
  EXPECT_TRUE(SameBits(a.state.second_moment, b.state.second_moment));
  EXPECT_EQ(a.state.iteration, kSteps);
  EXPECT_EQ(b.state.iteration, kSteps);
  EXPECT_EQ(a.state.adam_step, b.state.adam_step);
  EXPECT_EQ(a.state.epoch, b.state.epoch);
  EXPECT_EQ(a.state.batch_in_epoch, b.state.batch_in_epoch);
  EXPECT_EQ(a.state.order, b.state.order);
  EXPECT_EQ(a.state.rng, b.state.rng);
  EXPECT_EQ(a.best_score, b.best_score);
  EXPECT_TRUE(SameBits(Read(dir_ + "/straight/best.ckpt").parameters,
                       Read(dir_ + "/resumed/best.ckpt").parameters));
  // The resumed run's weights moved in its second half.
  EXPECT_FALSE(SameBits(b.parameters, middle.parameters));

  const std::vector<nlohmann::json> la = LogRecords(dir_ + "/straight/train_log.jsonl");
  const std::vector<nlohmann::json> lb = LogRecords(dir_ + "/resumed/train_log.jsonl");
  ASSERT_EQ(la.size(), static_cast<size_t>(kSteps));
  ASSERT_EQ(lb.size(), la.size());
  for (size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i], lb[i]) << "step " << i + 1;
}

// A run started with 2 shards (here explicitly; runs from before the
// default changed had one per thread) and resumed without --shards keeps
// its 2, where the default for a batch of 2 would be 1: the same bits as
// the uninterrupted 2-shard run.
TEST_F(NetResumeTest, ResumedWithoutShardsKeepsTheRunsShardCount) {
  constexpr int kSteps = 6;
  std::string error;
  NetTrainingResult result;
  NetTrainingOptions straight = test::QuickTraining(cache_path_, dir_ + "/straight");
  straight.adam.max_iterations = kSteps;
  straight.shards = 2;
  ASSERT_TRUE(TrainNetwork(straight, &result, &error)) << error;
  ASSERT_EQ(result.total_shards, 2);

  NetTrainingOptions first_half = straight;
  first_half.run_dir = dir_ + "/resumed";
  first_half.adam.max_iterations = kSteps / 2;
  ASSERT_TRUE(TrainNetwork(first_half, &result, &error)) << error;
  NetTrainingOptions second_half = first_half;
  second_half.adam.max_iterations = kSteps;
  second_half.shards = 0;
  second_half.resume = true;
  EXPECT_EQ(StoredShards(second_half, 1), 2);
  EXPECT_EQ(LocalShards(second_half, 1), 1);  // what a new run of this batch would get
  ASSERT_TRUE(TrainNetwork(second_half, &result, &error)) << error;
  EXPECT_EQ(result.total_shards, 2);
  EXPECT_TRUE(SameBits(Read(dir_ + "/straight/last.ckpt").parameters,
                       Read(dir_ + "/resumed/last.ckpt").parameters));

  // Not resuming, or with --shards given, the options stand.
  NetTrainingOptions fresh = second_half;
  fresh.resume = false;
  EXPECT_EQ(StoredShards(fresh, 1), 0);
  second_half.shards = 3;
  EXPECT_EQ(StoredShards(second_half, 1), 3);
  // A total the ranks do not divide falls back to the default.
  second_half.shards = 0;
  EXPECT_EQ(StoredShards(second_half, 3), 0);
}

TEST_F(NetResumeTest, ResumeAfterACompletedRunChangesNothing) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.adam.max_epochs = 1;
  std::string error;
  NetTrainingResult result;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  const Checkpoint before = Read(dir_ + "/run/last.ckpt");
  o.resume = true;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  // Nothing is trained or written: the run says it is complete.
  EXPECT_TRUE(result.already_complete);
  EXPECT_EQ(result.completed_steps, before.state.iteration);
  EXPECT_TRUE(result.summary.records.empty());
  EXPECT_TRUE(SameBits(Read(dir_ + "/run/last.ckpt").parameters, before.parameters));
}

// The pid of a process that has exited (so no live process owns a temporary
// named after it).
pid_t DeadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

TEST_F(NetResumeTest, ResumeRemovesTemporariesOfAKilledRunButNotOfALiveOne) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.adam.max_iterations = 2;
  std::string error;
  NetTrainingResult result;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  // What kill -9 in the middle of writing the report or the options leaves.
  const std::string dead = dir_ + "/run/solver_report.txt.tmp." + std::to_string(DeadPid());
  const std::string dead_options = dir_ + "/run/options.json.tmp." + std::to_string(DeadPid());
  const std::string live = dir_ + "/run/solver_report.txt.tmp.1";  // pid 1 is always alive
  for (const std::string& path : {dead, dead_options, live}) std::ofstream(path) << "partial";
  o.adam.max_iterations = 4;
  o.resume = true;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  EXPECT_FALSE(Exists(dead));
  EXPECT_FALSE(Exists(dead_options));
  EXPECT_TRUE(Exists(live));
}

// A run killed while rewriting last.ckpt after its last step is complete
// (last.ckpt holds every step); resuming it trains nothing but still removes
// the killed writer's temporary.
TEST_F(NetResumeTest, ResumeOfACompleteRunRemovesTemporariesOfAKilledRun) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.adam.max_iterations = 2;
  std::string error;
  NetTrainingResult result;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  const std::string dead = dir_ + "/run/last.ckpt.tmp." + std::to_string(DeadPid());
  std::ofstream(dead) << "partial";
  o.resume = true;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  EXPECT_TRUE(result.already_complete);
  EXPECT_FALSE(Exists(dead));
}

// A run killed after its last last.ckpt but before run_summary.json: the
// resume does no step, writes the report, and leaves the checkpoint's bytes.
TEST_F(NetResumeTest, ResumeOfACompleteRunWithoutItsReportWritesIt) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.adam.max_iterations = 2;
  std::string error;
  NetTrainingResult result;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  std::string before, after;
  ASSERT_TRUE(io::ReadFileToString(dir_ + "/run/last.ckpt", &before, &error)) << error;
  std::filesystem::remove(dir_ + "/run/run_summary.json");
  o.resume = true;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  EXPECT_FALSE(result.already_complete);
  EXPECT_TRUE(Exists(dir_ + "/run/run_summary.json"));
  ASSERT_TRUE(io::ReadFileToString(dir_ + "/run/last.ckpt", &after, &error)) << error;
  EXPECT_EQ(before, after);
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  EXPECT_TRUE(result.already_complete);
}

}  // namespace
}  // namespace ssli::solver
