// The trainer's run directory (solver/net_trainer.h): options.json,
// last.ckpt / best.ckpt (best by validation minFDE_6, checked against the
// log), train_log.jsonl at the requested intervals with validation at the
// requested epochs, run_summary.json, solver_report.txt; and the LBFGS
// variant through Ceres, alone and after an Adam run.
#include "solver/net_trainer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "solver/checkpoint.h"
#include "tests/solver/net_test_util.h"

namespace ssli::solver {
namespace {

using Json = nlohmann::json;

class NetTrainerTest : public test::LabeledSamplesTest {};

std::vector<Json> Log(const std::string& run) {
  std::vector<Json> records;
  std::ifstream in(run + "/train_log.jsonl");
  for (std::string line; std::getline(in, line);) records.push_back(Json::parse(line));
  return records;
}

Json ReadJson(const std::string& path) {
  std::string text, error;
  EXPECT_TRUE(io::ReadFileToString(path, &text, &error)) << error;
  return Json::parse(text);
}

Checkpoint ReadCkpt(const std::string& path) {
  Checkpoint c;
  std::string error;
  EXPECT_TRUE(ReadCheckpoint(path, "", &c, &error)) << error;
  return c;
}

TEST_F(NetTrainerTest, TheRunDirectoryHoldsTheRun) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.adam.max_epochs = 3;
  o.adam.learning_rate = 3e-3;
  NetTrainingResult result;
  std::string error;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  EXPECT_EQ(result.summary.termination_type, TerminationType::kCompleted);
  EXPECT_EQ(result.train.scenes, 5);
  EXPECT_EQ(result.val.targets_with_future, 5);
  EXPECT_GT(result.scenes_per_second, 0.0);
  EXPECT_EQ(result.last_validation.count, 5);

  const Json options = ReadJson(o.run_dir + "/options.json");
  EXPECT_EQ(options["train_scenes"], 5);
  EXPECT_EQ(options["adam"]["batch_size"], 2);
  EXPECT_EQ(options["net"]["use_a2a"], true);
  EXPECT_EQ(options["loss"]["pretext"]["rg"], true);
  EXPECT_EQ(options["loss"]["pretext"]["ti"], false);

  // Validation at every epoch end; best.ckpt is the epoch with the lowest minFDE_6.
  const std::vector<Json> log = Log(o.run_dir);
  ASSERT_EQ(log.size(), 9u);
  double best = std::numeric_limits<double>::infinity();
  int64_t best_step = -1;
  for (const Json& r : log) {
    ASSERT_EQ(r.contains("val"), r["step"].get<int>() % 3 == 0) << r.dump();
    if (!r.contains("val")) continue;
    EXPECT_EQ(r["val"]["targets"], 5);
    const double fde = r["val"]["min_fde_6"];
    if (fde < best) best = fde, best_step = r["step"];
  }
  const Checkpoint last = ReadCkpt(o.run_dir + "/last.ckpt");
  const Checkpoint best_ckpt = ReadCkpt(o.run_dir + "/best.ckpt");
  EXPECT_EQ(last.state.iteration, 9);
  EXPECT_EQ(last.state.epoch, 3);
  EXPECT_EQ(best_ckpt.state.iteration, best_step);
  EXPECT_FLOAT_EQ(best_ckpt.best_score, best);
  EXPECT_FLOAT_EQ(last.best_score, best);
  EXPECT_FLOAT_EQ(result.best_score, best);
  EXPECT_EQ(last.options_json, best_ckpt.options_json);

  const Json summary = ReadJson(o.run_dir + "/run_summary.json");
  EXPECT_EQ(summary["termination"], "COMPLETED");
  EXPECT_EQ(summary["iterations"], 9);
  EXPECT_EQ(summary["accepted"], 9);
  EXPECT_GT(summary["time"]["backward"].get<double>(), 0.0);
  std::string report;
  ASSERT_TRUE(io::ReadFileToString(o.run_dir + "/solver_report.txt", &report, &error)) << error;
  EXPECT_NE(report.find("ssli training report (adam)"), std::string::npos);
  EXPECT_NE(report.find("range_gap"), std::string::npos);
}

TEST_F(NetTrainerTest, WithoutAValidationSetTheBestIsByTrainingLoss) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.val_cache.clear();
  o.adam.max_epochs = 3;
  NetTrainingResult result;
  std::string error;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  EXPECT_EQ(result.last_validation.count, 0);
  // The epochs' mean training losses, from the log.
  std::vector<double> sums(3, 0.0);
  for (const Json& r : Log(o.run_dir)) {
    EXPECT_FALSE(r.contains("val"));
    sums[r["epoch"].get<int>()] += r["loss"].get<double>() / 3;
  }
  const int best_epoch =
      static_cast<int>(std::min_element(sums.begin(), sums.end()) - sums.begin());
  const Checkpoint best = ReadCkpt(o.run_dir + "/best.ckpt");
  EXPECT_NEAR(best.best_score, sums[best_epoch], 1e-9 * sums[best_epoch]);
  EXPECT_EQ(best.state.epoch, best_epoch + 1);
}

TEST_F(NetTrainerTest, LoggingAndValidationIntervals) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.validate_every_epochs = 2;
  o.log_every_iterations = 4;
  NetTrainingResult result;
  std::string error;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  std::set<int> logged, validated;
  for (const Json& r : Log(o.run_dir)) {
    logged.insert(r["step"].get<int>());
    if (r.contains("val")) validated.insert(r["step"].get<int>());
  }
  EXPECT_EQ(logged, (std::set<int>{3, 4, 6, 8, 9, 12}));  // every 4th and every epoch end
  EXPECT_EQ(validated, (std::set<int>{6, 12}));           // the ends of epochs 1 and 3

  // Without periodic validation the final weights are still validated.
  NetTrainingOptions end_only = test::QuickTraining(cache_path_, dir_ + "/end_only");
  end_only.validate_every_epochs = 0;
  end_only.adam.max_epochs = 1;
  ASSERT_TRUE(TrainNetwork(end_only, &result, &error)) << error;
  EXPECT_EQ(result.last_validation.count, 5);
  EXPECT_TRUE(std::isfinite(result.best_score));
  EXPECT_TRUE(std::filesystem::exists(end_only.run_dir + "/best.ckpt"));
}

// Step-based validation (learning curves of short runs): every 5th step,
// whatever the epoch boundaries (3 steps per epoch here).
TEST_F(NetTrainerTest, ValidationEveryNSteps) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/steps");
  o.validate_every_epochs = 0;
  o.validate_every_iterations = 5;
  o.log_every_iterations = 4;  // validated steps are logged anyway
  NetTrainingResult result;
  std::string error;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  std::set<int> validated;
  for (const Json& r : Log(o.run_dir))
    if (r.contains("val")) validated.insert(r["step"].get<int>());
  EXPECT_EQ(validated, (std::set<int>{5, 10}));
  EXPECT_EQ(result.last_validation.count, 5);  // and the final weights (step 12)

  o.validate_every_iterations = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("validate_every_iterations"), std::string::npos) << error;
}

TEST_F(NetTrainerTest, LbfgsThroughCeres) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.solver = TrainingSolver::kLbfgs;
  o.lbfgs_batch_size = 5;
  o.lbfgs_max_iterations = 6;
  NetTrainingResult result;
  std::string error;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  ASSERT_TRUE(result.ran_lbfgs);
  // Steps are LBFGS iterations >= 1 (iteration 0, the start point, is not one).
  ASSERT_GE(result.summary.records.size(), 2u);
  EXPECT_LE(result.summary.records.size(), 6u);
  EXPECT_EQ(result.summary.records.front().iteration, 1);
  EXPECT_LT(result.summary.records.back().loss, result.lbfgs.ceres.initial_cost);
  EXPECT_EQ(result.summary.records.front().batch_size, 5);
  const Checkpoint last = ReadCkpt(o.run_dir + "/last.ckpt");
  EXPECT_FALSE(last.state.initialized);  // no Adam state, only the step count
  EXPECT_EQ(last.state.iteration, static_cast<int64_t>(result.summary.records.size()));
  std::string report;
  ASSERT_TRUE(io::ReadFileToString(o.run_dir + "/solver_report.txt", &report, &error)) << error;
  EXPECT_NE(report.find("Solver Summary"), std::string::npos) << report;  // Ceres' FullReport
  const std::vector<Json> log = Log(o.run_dir);
  ASSERT_EQ(log.size(), result.summary.records.size());
  for (size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i]["step"], static_cast<int>(i));  // 0-based, as Adam's
    EXPECT_EQ(log[i]["solver"], "lbfgs");
  }
}

TEST_F(NetTrainerTest, LbfgsFineTunesAnAdamRun) {
  NetTrainingOptions o = test::QuickTraining(cache_path_, dir_ + "/run");
  o.adam.max_epochs = 1;
  NetTrainingResult result;
  std::string error;
  ASSERT_TRUE(TrainNetwork(o, &result, &error)) << error;
  const Checkpoint adam = ReadCkpt(o.run_dir + "/last.ckpt");
  NetTrainingOptions fine = o;
  fine.solver = TrainingSolver::kLbfgs;
  fine.resume = true;
  fine.lbfgs_batch_size = 5;
  fine.lbfgs_max_iterations = 3;
  ASSERT_TRUE(TrainNetwork(fine, &result, &error)) << error;
  // It started from the Adam run's weights: Ceres' initial cost is their loss.
  ObjectiveEvaluation ev;
  test::NetUnderTest t(o.net, &cache_, 1);
  ASSERT_TRUE(t.objective->Evaluate(std::vector<int64_t>{0, 1, 2, 3, 4}, adam.parameters.data(),
                                    &ev, nullptr));
  EXPECT_NEAR(result.lbfgs.ceres.initial_cost, ev.total, 1e-6 * ev.total);
  const std::vector<Json> log = Log(o.run_dir);
  const size_t lbfgs_steps = result.summary.records.size();
  ASSERT_EQ(log.size(), 3 + lbfgs_steps);
  EXPECT_EQ(log[3]["step"], 3);  // the step after Adam's last (2)
  EXPECT_EQ(log[3]["solver"], "lbfgs");
  // Adam cannot continue an LBFGS checkpoint; LBFGS can, and the log goes on.
  NetTrainingOptions adam_again = o;
  adam_again.resume = true;
  adam_again.adam.max_epochs = 2;
  EXPECT_FALSE(TrainNetwork(adam_again, &result, &error));
  EXPECT_NE(error.find("holds no Adam state"), std::string::npos) << error;
  ASSERT_TRUE(TrainNetwork(fine, &result, &error)) << error;
  const std::vector<Json> longer = Log(o.run_dir);
  ASSERT_EQ(longer.size(), 3 + lbfgs_steps + result.summary.records.size());
  EXPECT_EQ(longer[3 + lbfgs_steps]["step"], static_cast<int>(3 + lbfgs_steps));
}

}  // namespace
}  // namespace ssli::solver
