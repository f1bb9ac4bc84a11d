// The trainer's validation numbers (NetTrainingResult::last_validation,
// the "val" records of train_log.jsonl) are metrics/displacement's (SPEC
// §7) on the same forecasts: a short run on the labeled real samples,
// validated on them, against minADE_6 / minFDE_6 / MR_6 / minFDE_1 that
// metrics/ computes from the run's last.ckpt forecasts. Equal bit for bit:
// the same modes, the same order of sums.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "metrics/displacement.h"
#include "metrics/forecast.h"
#include "solver/net_trainer.h"
#include "solver/predict.h"
#include "study/target_validation.h"
#include "tests/solver/net_test_util.h"

namespace ssli::study {
namespace {

struct DirectMeans {
  metrics::DisplacementMeans k6, k1;
};

// metrics/displacement's means over the targets of `predictions`, in
// record order.
DirectMeans MetricsOf(const std::vector<solver::ScenePrediction>& predictions) {
  metrics::DisplacementOptions six, one;
  one.k = 1;
  DirectMeans means;
  for (const solver::ScenePrediction& p : predictions) {
    EXPECT_TRUE(p.finite) << p.name;
    if (p.actors.empty()) continue;
    const metrics::AgentForecast agent = PredictedActorForecast(p.actors[0]);
    const metrics::AgentDisplacement d6 = metrics::EvaluateAgentDisplacement(agent, six);
    if (!d6.evaluated) continue;
    means.k6.Add(d6);
    means.k1.Add(metrics::EvaluateAgentDisplacement(agent, one));
  }
  return means;
}

// The last record of train_log.jsonl that carries "val".
nlohmann::json LastValRecord(const std::string& log_path) {
  std::ifstream in(log_path);
  nlohmann::json last;
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json record = nlohmann::json::parse(line);
    if (record.contains("val")) last = record["val"];
  }
  return last;
}

class ValidationMetricsTest : public solver::test::LabeledSamplesTest {};

TEST_F(ValidationMetricsTest, TrainerValidationEqualsMetricsDisplacementOnTheSameForecasts) {
  for (const char* pretext : {"rg", "all"}) {
    SCOPED_TRACE(pretext);
    const std::string run = dir_ + "/run_" + pretext;
    solver::NetTrainingOptions o = solver::test::QuickTraining(cache_path_, run, pretext);
    o.adam.max_epochs = 2;
    solver::NetTrainingResult result;
    std::string error;
    ASSERT_TRUE(solver::TrainNetwork(o, &result, &error)) << error;

    solver::TrainedNet trained;
    ASSERT_TRUE(solver::LoadTrainedNet(run + "/last.ckpt", &trained, &error)) << error;
    solver::PredictOptions predict;
    predict.batch_size = o.validation_batch_size;  // the batches validation forms
    std::vector<solver::ScenePrediction> predictions;
    ASSERT_TRUE(solver::PredictScenes(trained, cache_, predict, &predictions, &error)) << error;
    const DirectMeans direct = MetricsOf(predictions);
    ASSERT_GT(direct.k6.count(), 0);

    const auto& v = result.last_validation;
    EXPECT_EQ(v.count, direct.k6.count());
    EXPECT_EQ(v.non_finite, 0);
    EXPECT_EQ(v.min_ade_6, direct.k6.MinAde());
    EXPECT_EQ(v.min_fde_6, direct.k6.MinFde());
    EXPECT_EQ(v.miss_rate_6, direct.k6.MissRate());
    EXPECT_EQ(v.min_fde_1, direct.k1.MinFde());
    // The log's last validation is the same one (the run ends on an epoch end).
    const nlohmann::json logged = LastValRecord(run + "/train_log.jsonl");
    ASSERT_TRUE(logged.is_object());
    EXPECT_EQ(logged["targets"].get<int>(), direct.k6.count());
    EXPECT_EQ(logged["min_fde_6"].get<double>(), direct.k6.MinFde());
    EXPECT_EQ(logged["min_ade_6"].get<double>(), direct.k6.MinAde());
    EXPECT_EQ(logged["miss_rate_6"].get<double>(), direct.k6.MissRate());
    EXPECT_EQ(logged["min_fde_1"].get<double>(), direct.k1.MinFde());
  }
}

}  // namespace
}  // namespace ssli::study
