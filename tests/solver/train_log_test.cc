#include "solver/train_log.h"

#include <cmath>
#include <fstream>
#include <sstream>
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
using test::NonFiniteInjector;
using test::TestDir;
using ::testing::HasSubstr;

std::vector<nlohmann::json> ReadLines(const std::string& path) {
  std::string text, error;
  EXPECT_TRUE(io::ReadFileToString(path, &text, &error)) << error;
  std::vector<nlohmann::json> records;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) records.push_back(nlohmann::json::parse(line));
  return records;
}

TEST(TrainLogTest, OneRecordPerStepWithEveryField) {
  const std::string path = TestDir() + "/train_log.jsonl";
  TrainLogWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, -1, &error)) << error;
  TrainLogCallback callback(&writer, 1);
  LinearRegressionObjective objective(12, 1);
  AdamOptions options;
  options.batch_size = 4;
  options.max_epochs = 2;
  options.decay_at_iteration = 4;
  options.callbacks = {&callback};
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  const std::vector<nlohmann::json> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), 6u);
  for (size_t i = 0; i < lines.size(); ++i) {
    const nlohmann::json& j = lines[i];
    const IterationRecord& r = summary.records[i];
    EXPECT_EQ(j["step"], static_cast<int64_t>(i + 1));
    EXPECT_EQ(j["epoch"], static_cast<int>(i / 3));
    EXPECT_EQ(j["batch_size"], 4);
    EXPECT_EQ(j["accepted"], true);
    EXPECT_EQ(j["loss"].get<double>(), r.loss);  // exact: JSON doubles round-trip
    EXPECT_EQ(j["terms"]["squared_error"].get<double>(), r.terms[0]);
    EXPECT_EQ(j["grad_norm"].get<double>(), r.gradient_norm);
    EXPECT_EQ(j["grad_norm_blocks"]["weights"].get<double>(), r.block_gradient_norms[0]);
    EXPECT_EQ(j["grad_norm_blocks"]["bias"].get<double>(), r.block_gradient_norms[1]);
    EXPECT_EQ(j["learning_rate"].get<double>(), i < 4 ? 1e-3 : 1e-4);
    EXPECT_EQ(j["time"]["data"].get<double>(), 0.001);
    EXPECT_EQ(j["time"]["forward"].get<double>(), 0.002);
    EXPECT_EQ(j["time"]["backward"].get<double>(), 0.003);
    EXPECT_TRUE(j["time"].contains("update"));
    EXPECT_TRUE(j["time"].contains("iteration"));
  }
}

TEST(TrainLogTest, EveryNthStepPlusRejectedStepsAndEpochEnds) {
  const std::string path = TestDir() + "/train_log.jsonl";
  TrainLogWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, -1, &error)) << error;
  TrainLogCallback callback(&writer, 4);
  LinearRegressionObjective inner(10, 1);
  NonFiniteInjector objective(&inner);
  objective.nan_loss_calls = {1};
  AdamOptions options;
  options.batch_size = 2;  // 5 batches per epoch
  options.max_epochs = 2;
  options.callbacks = {&callback};
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  std::vector<int64_t> steps;
  const std::vector<nlohmann::json> lines = ReadLines(path);
  for (const nlohmann::json& j : lines) steps.push_back(j["step"]);
  EXPECT_EQ(steps, (std::vector<int64_t>{2, 4, 5, 8, 10}));  // 2 rejected, 5 and 10 epoch ends
  EXPECT_TRUE(lines[0]["loss"].is_null());
  EXPECT_EQ(lines[0]["accepted"], false);
}

TEST(TrainLogTest, ResumeKeepsRecordsThroughTheCheckpointStep) {
  const std::string path = TestDir() + "/train_log.jsonl";
  std::string error;
  std::string text;
  for (int step = 1; step <= 10; ++step) {
    text += "{\"step\":" + std::to_string(step) + ",\"loss\":1.0}\n";
  }
  text += "{\"step\":11,\"lo";  // torn by a crash
  ASSERT_TRUE(io::WriteFileAtomically(path, text, &error)) << error;
  {
    TrainLogWriter writer;
    ASSERT_TRUE(writer.Open(path, 6, &error)) << error;
    ASSERT_TRUE(writer.Append({{"step", 7}, {"loss", 0.5}}, &error)) << error;
  }
  const std::vector<nlohmann::json> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(lines[i]["step"], i + 1);
  EXPECT_EQ(lines[6]["loss"], 0.5);
}

TEST(TrainLogTest, MalformedRecordInTheMiddleIsAnErrorWithItsLine) {
  const std::string path = TestDir() + "/train_log.jsonl";
  std::string error;
  ASSERT_TRUE(io::WriteFileAtomically(path, "{\"step\":1}\ngarbage\n{\"step\":3}\n", &error));
  TrainLogWriter writer;
  EXPECT_FALSE(writer.Open(path, 2, &error));
  EXPECT_EQ(error, path + ":2: not a train-log record");
  std::string text;
  ASSERT_TRUE(io::ReadFileToString(path, &text, &error));
  EXPECT_THAT(text, HasSubstr("garbage"));  // nothing overwritten
}

TEST(TrainLogTest, NewRunStartsEmptyAndMissingFileIsFineOnResume) {
  const std::string dir = TestDir();
  std::string error;
  ASSERT_TRUE(io::WriteFileAtomically(dir + "/a.jsonl", "{\"step\":1}\n", &error));
  {
    TrainLogWriter writer;
    ASSERT_TRUE(writer.Open(dir + "/a.jsonl", -1, &error)) << error;
  }
  std::string text;
  ASSERT_TRUE(io::ReadFileToString(dir + "/a.jsonl", &text, &error));
  EXPECT_EQ(text, "");
  TrainLogWriter writer;
  EXPECT_TRUE(writer.Open(dir + "/missing.jsonl", 5, &error)) << error;
}

}  // namespace
}  // namespace ssli::solver
