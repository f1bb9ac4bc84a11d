// Bad input to the trainer (solver/net_trainer.h): a missing, truncated or
// corrupted cache, an unlabeled cache for pretext training, an empty
// training set, a run directory holding a run, a missing, corrupted or
// other-architecture checkpoint, and resume options that change the run --
// each a clear error, with nothing in the run directory created or
// overwritten.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "solver/predict.h"
#include "tests/solver/net_test_util.h"

namespace ssli::solver {
namespace {

namespace fs = std::filesystem;

class NetTrainerInputTest : public test::LabeledSamplesTest {
 protected:
  // Every file of `dir` with its bytes (empty map if it does not exist).
  static std::map<std::string, std::string> Snapshot(const std::string& dir) {
    std::map<std::string, std::string> files;
    std::error_code ec;
    if (!fs::exists(dir, ec)) return files;
    for (const auto& entry : fs::directory_iterator(dir)) {
      std::string bytes, error;
      EXPECT_TRUE(io::ReadFileToString(entry.path().string(), &bytes, &error)) << error;
      files[entry.path().filename().string()] = bytes;
    }
    return files;
  }

  // Expects TrainNetwork to fail with a message containing `needle` and to
  // leave `o.run_dir` as it was.
  void ExpectRejected(const NetTrainingOptions& o, const std::string& needle) {
    const auto before = Snapshot(o.run_dir);
    NetTrainingResult result;
    std::string error;
    EXPECT_FALSE(TrainNetwork(o, &result, &error));
    EXPECT_NE(error.find(needle), std::string::npos) << "error: " << error;
    EXPECT_EQ(Snapshot(o.run_dir), before) << "run dir changed; error: " << error;
  }

  std::string CopyWithByteFlipped(const std::string& from, const std::string& to, long offset) {
    std::string bytes, error;
    EXPECT_TRUE(io::ReadFileToString(from, &bytes, &error)) << error;
    if (offset < 0) offset += static_cast<long>(bytes.size());
    bytes[offset] ^= 0x5a;
    std::ofstream(to, std::ios::binary) << bytes;
    return to;
  }

  // A completed one-epoch run in dir_/run.
  NetTrainingOptions CompletedRun() {
    NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
    o.adam.max_epochs = 1;
    NetTrainingResult result;
    std::string error;
    EXPECT_TRUE(TrainNetwork(o, &result, &error)) << error;
    return o;
  }
};

TEST_F(NetTrainerInputTest, MissingCache) {
  NetTrainingOptions o = test::QuickTraining(dir_ + "/nope.cache", dir_ + "/run");
  ExpectRejected(o, dir_ + "/nope.cache");
  EXPECT_FALSE(fs::exists(dir_ + "/run"));
  o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.val_cache = dir_ + "/missing_val.cache";
  ExpectRejected(o, "missing_val.cache");
  EXPECT_FALSE(fs::exists(dir_ + "/run"));
}

TEST_F(NetTrainerInputTest, ValidationCacheWithoutScorer) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.validation = nullptr;
  ExpectRejected(o, "validation scorer");
  EXPECT_FALSE(fs::exists(dir_ + "/run"));
  o.val_cache.clear();  // no validation: no scorer needed
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
}

TEST_F(NetTrainerInputTest, TruncatedOrCorruptedCache) {
  std::string bytes, error;
  ASSERT_TRUE(io::ReadFileToString(cache_path_, &bytes, &error));
  std::ofstream(dir_ + "/truncated.cache", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  ExpectRejected(test::QuickTraining(dir_ + "/truncated.cache", dir_ + "/run"), "truncated.cache");
  // A flipped byte inside a scene record: found by the up-front scan.
  CopyWithByteFlipped(cache_path_, dir_ + "/corrupt.cache", static_cast<long>(bytes.size() / 2));
  ExpectRejected(test::QuickTraining(dir_ + "/corrupt.cache", dir_ + "/run"), "corrupt.cache");
  EXPECT_FALSE(fs::exists(dir_ + "/run"));
}

TEST_F(NetTrainerInputTest, PretextTrainingNeedsALabeledCache) {
  test::WritePlainCache(dir_ + "/plain.cache", test::SampleNames());
  ExpectRejected(test::QuickTraining(dir_ + "/plain.cache", dir_ + "/run", "rg"),
                 "no interaction labels");
  EXPECT_FALSE(fs::exists(dir_ + "/run"));
  // The main loss alone needs no labels.
  NetTrainingOptions o = test::QuickTraining(dir_ + "/plain.cache", dir_ + "/run", "none");
  o.adam.max_iterations = 1;
  NetTrainingResult result;
  std::string error;
  EXPECT_TRUE(TrainNetwork(o, &result, &error)) << error;
  EXPECT_EQ(result.summary.num_accepted, 1);
}

TEST_F(NetTrainerInputTest, EmptyTrainingSet) {
  io::DatasetCacheWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(dir_ + "/empty.cache", "{}", &error)) << error;
  ASSERT_TRUE(writer.Finish(&error)) << error;
  ExpectRejected(test::QuickTraining(dir_ + "/empty.cache", dir_ + "/run"), "empty training set");
  EXPECT_FALSE(fs::exists(dir_ + "/run"));
}

TEST_F(NetTrainerInputTest, ExistingRunWithoutResume) {
  const NetTrainingOptions o = CompletedRun();
  ExpectRejected(o, "already holds a run");
}

TEST_F(NetTrainerInputTest, ResumeWithoutCheckpoint) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.resume = true;
  ExpectRejected(o, "no checkpoint to resume from");
}

TEST_F(NetTrainerInputTest, CorruptedCheckpoint) {
  NetTrainingOptions o = CompletedRun();
  const std::string last = dir_ + "/run/last.ckpt";
  CopyWithByteFlipped(last, last + ".bad", -10);
  fs::rename(last + ".bad", last);
  o.resume = true;
  o.adam.max_epochs = 2;
  ExpectRejected(o, "last.ckpt");
  TrainedNet trained;
  std::string error;
  EXPECT_FALSE(LoadTrainedNet(last, &trained, &error));
  EXPECT_NE(error.find("last.ckpt"), std::string::npos) << error;
}

TEST_F(NetTrainerInputTest, CheckpointOfAnotherArchitecture) {
  NetTrainingOptions o = CompletedRun();
  o.resume = true;
  o.adam.max_epochs = 2;
  NetTrainingOptions other = o;
  other.net = test::VariantConfig("no_a2a", "rg");
  ExpectRejected(other, "architecture");
  other.net = test::VariantConfig("baseline", "rg", /*width=*/24);
  ExpectRejected(other, "architecture");
}

TEST_F(NetTrainerInputTest, ResumeThatWouldChangeTheRun) {
  NetTrainingOptions o = CompletedRun();
  o.resume = true;
  o.adam.max_epochs = 2;  // allowed
  NetTrainingOptions changed = o;
  changed.adam.batch_size = 3;
  ExpectRejected(changed, "\"adam\"");
  changed = o;
  changed.adam.seed = 8;
  ExpectRejected(changed, "\"adam\"");
  changed = o;
  changed.weights.lambda[0] = 2.0;
  ExpectRejected(changed, "\"loss\"");
  // Only the limits changed: the run continues.
  NetTrainingResult result;
  std::string error;
  EXPECT_TRUE(TrainNetwork(o, &result, &error)) << error;
  EXPECT_EQ(result.summary.first_iteration, 3);
  EXPECT_EQ(result.summary.records.size(), 3u);
}

TEST_F(NetTrainerInputTest, InvalidOptions) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.weights.enabled[1] = true;  // cd trained without a cd head
  ExpectRejected(o, "no head");
  o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.solver = static_cast<TrainingSolver>(7);
  ExpectRejected(o, "adam or lbfgs");
  o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.adam.batch_size = 0;
  ExpectRejected(o, "batch_size");
  EXPECT_FALSE(fs::exists(dir_ + "/run"));
}

}  // namespace
}  // namespace ssli::solver
