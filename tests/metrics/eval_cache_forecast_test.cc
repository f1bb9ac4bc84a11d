#include "metrics/eval_cache_forecast.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "interact/interaction_section.h"
#include "metrics/metrics_report.h"
#include "tests/metrics/eval_test_scene.h"

namespace ssli::metrics {
namespace {

using testing::EvalScene;
using testing::EvalSceneCity;
using testing::EvalSceneShifted;
using testing::kEvalSceneRows;

constexpr double kTol = 1e-9;  // frame -> city rounding (cos 90 deg is not exactly 0)

CachedSceneTruth Truth(bool labels = true) {
  CachedSceneTruth truth;
  std::string error;
  EXPECT_TRUE(ReadCachedSceneTruth(EvalScene("s1", labels), &truth, &error)) << error;
  return truth;
}

// One mode per row: the ground truth moved by shift[row] (rows listed in
// `missing` get no prediction).
std::vector<RowPrediction> Predictions(const std::vector<Eigen::Vector2d>& shift,
                                       const std::vector<int>& missing = {}) {
  std::vector<RowPrediction> rows(kEvalSceneRows);
  for (int r = 0; r < kEvalSceneRows; ++r) {
    if (std::find(missing.begin(), missing.end(), r) != missing.end()) continue;
    rows[r].modes = {EvalSceneShifted(r, shift[r])};
    rows[r].probabilities = {1.0};
  }
  return rows;
}

std::vector<Eigen::Vector2d> Perfect() {
  return std::vector<Eigen::Vector2d>(kEvalSceneRows, Eigen::Vector2d::Zero());
}

CachedSceneEvaluation Evaluate(const CachedSceneTruth& truth, std::vector<RowPrediction> rows) {
  CachedSceneEvaluation result;
  std::string error;
  EXPECT_TRUE(EvaluateCachedScene(truth, std::move(rows), SceneMetricsOptions(), &result, &error))
      << error;
  return result;
}

TEST(ReadCachedSceneTruthTest, ConvertsFrameToCityAndReadsLabels) {
  const CachedSceneTruth truth = Truth();
  EXPECT_EQ(truth.name, "s1");
  ASSERT_EQ(truth.actors.size(), 4u);
  EXPECT_EQ(truth.actors[0].track_id, "T");
  EXPECT_EQ(truth.actors[2].track_id, "B");
  EXPECT_EQ(truth.actors[2].agent_class, io::AgentClass::kCar);
  // Frame (k, 0) of the target is city (100, 50 + k); B starts at frame
  // (-10, -3.5) = city (103.5, 40).
  EXPECT_NEAR(truth.actors[0].truth[0].x(), 100.0, kTol);
  EXPECT_NEAR(truth.actors[0].truth[0].y(), 51.0, kTol);
  EXPECT_NEAR(truth.actors[0].truth[29].y(), 80.0, kTol);
  EXPECT_NEAR(truth.actors[1].truth[9].x(), 96.5, kTol);
  EXPECT_NEAR(truth.actors[1].truth[9].y(), 60.0, kTol);
  EXPECT_NEAR(truth.actors[2].current_xy.x(), 103.5, kTol);
  EXPECT_NEAR(truth.actors[2].current_xy.y(), 40.0, kTol);
  EXPECT_NEAR(truth.actors[3].truth[4].x(), 70.0, kTol);
  EXPECT_TRUE(truth.actors[2].truth_valid[11]);   // future step 12
  EXPECT_FALSE(truth.actors[2].truth_valid[12]);  // step 13
  EXPECT_EQ(
      std::count(truth.actors[2].truth_valid.begin(), truth.actors[2].truth_valid.end(), true), 12);
  EXPECT_TRUE(truth.labels_available);
  EXPECT_TRUE(truth.interactive);
  EXPECT_EQ(truth.interacting, (std::vector<int>{1, 2}));  // C (row 3) was dropped
  EXPECT_EQ(truth.interacting_weak, (std::vector<bool>{false, true}));
}

TEST(ReadCachedSceneTruthTest, SceneWithoutLabelSectionHasNoLabels) {
  const CachedSceneTruth truth = Truth(/*labels=*/false);
  EXPECT_FALSE(truth.labels_available);
  EXPECT_FALSE(truth.interactive);
  EXPECT_TRUE(truth.interacting.empty());
}

TEST(ReadCachedSceneTruthTest, MissingTiCountsAsWeak) {
  io::CachedScene scene = EvalScene("s1");
  interact::InteractionSection s;
  std::string error;
  ASSERT_TRUE(interact::DecodeInteractionSection(scene.sections[io::kSectionInteractionLabels], &s,
                                                 &error));
  s.pairs[0].labels[interact::PretextTask::kTypeOfInteraction].valid = false;
  s.pairs[0].labels[interact::PretextTask::kTypeOfInteraction].value =
      static_cast<int>(interact::Interaction::kCloseLead);
  scene.sections[io::kSectionInteractionLabels] = interact::EncodeInteractionSection(s);
  CachedSceneTruth truth;
  ASSERT_TRUE(ReadCachedSceneTruth(scene, &truth, &error)) << error;
  EXPECT_EQ(truth.interacting_weak, (std::vector<bool>{true, true}));
}

TEST(ReadCachedSceneTruthTest, RejectsLabelsForAMissingActorRow) {
  io::CachedScene scene = EvalScene("s1");
  interact::InteractionSection s;
  std::string error;
  ASSERT_TRUE(interact::DecodeInteractionSection(scene.sections[io::kSectionInteractionLabels], &s,
                                                 &error));
  s.pairs[1].actor = 7;
  scene.sections[io::kSectionInteractionLabels] = interact::EncodeInteractionSection(s);
  CachedSceneTruth truth;
  EXPECT_FALSE(ReadCachedSceneTruth(scene, &truth, &error));
  EXPECT_NE(error.find("s1: "), std::string::npos) << error;
  EXPECT_NE(error.find("actor row 7"), std::string::npos) << error;
}

TEST(ReadCachedSceneTruthTest, RejectsMalformedLabelSection) {
  io::CachedScene scene = EvalScene("s1");
  scene.sections[io::kSectionInteractionLabels] = "\x01\x02";
  CachedSceneTruth truth;
  std::string error;
  EXPECT_FALSE(ReadCachedSceneTruth(scene, &truth, &error));
  EXPECT_NE(error.find("s1: interaction labels"), std::string::npos) << error;
}

TEST(EvaluateCachedSceneTest, PerfectPredictionsScoreZero) {
  const CachedSceneEvaluation r = Evaluate(Truth(), Predictions(Perfect()));
  ASSERT_TRUE(r.scored);
  const SceneMetrics& m = r.metrics;
  EXPECT_EQ(m.num_agents, 4);
  EXPECT_EQ(m.target_track, "T");
  EXPECT_NEAR(m.target_k6.fde, 0.0, kTol);
  EXPECT_NEAR(m.target_k6.ade, 0.0, kTol);
  EXPECT_FALSE(m.target_k6.miss);
  EXPECT_NEAR(m.target_k1.fde, 0.0, kTol);
  EXPECT_EQ(m.cam_1, 0);
  EXPECT_EQ(m.cam_6, 0);
  EXPECT_TRUE(m.labels_available);
  EXPECT_TRUE(m.interactive);
  ASSERT_EQ(m.interacting.size(), 2u);
  EXPECT_EQ(m.interacting[0].track_id, "A");
  EXPECT_FALSE(m.interacting[0].weak);
  EXPECT_EQ(m.interacting[1].track_id, "B");
  EXPECT_TRUE(m.interacting[1].weak);
  EXPECT_NEAR(m.interacting[1].k6.fde, 0.0, kTol);
  EXPECT_EQ(r.actors_unpredicted, 0);
  EXPECT_EQ(r.pairs_unpredicted, 0);
}

TEST(EvaluateCachedSceneTest, TargetShiftedByThreeMetresMisses) {
  std::vector<Eigen::Vector2d> shift = Perfect();
  shift[0] = {3.0, 0.0};  // across its lane, away from A: no CAM event
  const CachedSceneEvaluation r = Evaluate(Truth(), Predictions(shift));
  ASSERT_TRUE(r.scored);
  const SceneMetrics& m = r.metrics;
  EXPECT_NEAR(m.target_k6.fde, 3.0, kTol);
  EXPECT_NEAR(m.target_k6.ade, 3.0, kTol);
  EXPECT_TRUE(m.target_k6.miss);                  // 3 > 2 m
  EXPECT_NEAR(m.target_k6.brier_fde, 3.0, kTol);  // p = 1
  EXPECT_NEAR(m.target_k1.fde, 3.0, kTol);
  EXPECT_EQ(m.cam_6, 0);
  const MetricsReport report = AggregateMetrics({m});
  EXPECT_NEAR(report.all.k6.MinFde(), 3.0, kTol);
  EXPECT_DOUBLE_EQ(report.all.k6.MissRate(), 1.0);
  EXPECT_NEAR(report.curated.k6.MinFde(), 3.0, kTol);
  EXPECT_TRUE(std::isnan(report.NiMinFde6()));  // the only scene is interactive
}

TEST(EvaluateCachedSceneTest, TopModeForKOneAndBestModeForKSix) {
  CachedSceneTruth truth = Truth();
  std::vector<RowPrediction> rows = Predictions(Perfect());
  // Target: the most probable mode runs 5 m ahead (along +y, its heading);
  // the perfect mode has probability 0.1.
  rows[0].modes = {EvalSceneShifted(0, {0.0, 5.0}), EvalSceneShifted(0, {0.0, 1.0}),
                   EvalSceneShifted(0, {0.0, 0.0})};
  rows[0].probabilities = {0.6, 0.3, 0.1};
  const CachedSceneEvaluation r = Evaluate(truth, std::move(rows));
  const SceneMetrics& m = r.metrics;
  EXPECT_NEAR(m.target_k1.fde, 5.0, kTol);
  EXPECT_TRUE(m.target_k1.miss);
  EXPECT_NEAR(m.target_k6.fde, 0.0, kTol);
  EXPECT_EQ(m.target_k6.mode, 2);
  EXPECT_NEAR(m.target_k6.brier_fde, 0.81, kTol);  // 0 + (1 - 0.1)^2
  // K = 1 judges the 5 m-ahead mode: 6.1 m from A's truth, no event.
  EXPECT_EQ(m.cam_1, 0);
  EXPECT_EQ(m.cam_6, 0);
}

TEST(EvaluateCachedSceneTest, PredictionIntoTheNeighbourCountsCamEvents) {
  std::vector<Eigen::Vector2d> shift = Perfect();
  shift[0] = {-2.5, 0.0};  // 1.0 m from A's (true) path, which is 3.5 m away
  const CachedSceneEvaluation r = Evaluate(Truth(), Predictions(shift));
  const SceneMetrics& m = r.metrics;
  EXPECT_NEAR(m.target_k6.fde, 2.5, kTol);
  EXPECT_TRUE(m.target_k6.miss);
  EXPECT_EQ(m.cam_1, 30);  // every future step, pair (T, A)
  EXPECT_EQ(m.cam_6, 30);
  const MetricsReport report = AggregateMetrics({m});
  EXPECT_DOUBLE_EQ(report.all.Cam6(), 30.0);  // one scene
  EXPECT_DOUBLE_EQ(report.curated.Cam6(), 30.0);
}

TEST(EvaluateCachedSceneTest, InteractingAgentWithPartialTruthUsesItsLastValidStep) {
  std::vector<Eigen::Vector2d> shift = Perfect();
  shift[2] = {0.0, 1.5};  // B: truth ends at step 12, FDE taken there
  const CachedSceneEvaluation r = Evaluate(Truth(), Predictions(shift));
  const SceneMetrics& m = r.metrics;
  ASSERT_EQ(m.interacting.size(), 2u);
  EXPECT_NEAR(m.interacting[1].k6.fde, 1.5, kTol);
  EXPECT_EQ(m.interacting[1].k6.fde_step, 12);
  const MetricsReport report = AggregateMetrics({m});
  EXPECT_NEAR(report.IMinFde6All(), 0.75, kTol);    // (A 0 + B 1.5) / 2
  EXPECT_NEAR(report.IMinFde6Strong(), 0.0, kTol);  // A only (B is weak)
  EXPECT_EQ(report.interacting_pairs, 2);
  EXPECT_EQ(report.strong_pairs, 1);
}

TEST(EvaluateCachedSceneTest, MissingInteractingAgentStaysListedUnevaluated) {
  std::vector<Eigen::Vector2d> shift = Perfect();
  shift[1] = {0.0, 1.0};  // A 1 m off
  const CachedSceneEvaluation r = Evaluate(Truth(), Predictions(shift, /*missing=*/{2}));
  ASSERT_TRUE(r.scored);
  EXPECT_EQ(r.actors_unpredicted, 1);
  EXPECT_EQ(r.pairs_unpredicted, 1);
  const SceneMetrics& m = r.metrics;
  EXPECT_EQ(m.num_agents, 3);
  EXPECT_TRUE(m.interactive);
  ASSERT_EQ(m.interacting.size(), 2u);
  EXPECT_EQ(m.interacting[0].track_id, "A");
  EXPECT_TRUE(m.interacting[0].k6.evaluated);
  EXPECT_EQ(m.interacting[1].track_id, "B");
  EXPECT_EQ(m.interacting[1].agent, -1);
  EXPECT_FALSE(m.interacting[1].k6.evaluated);
  EXPECT_TRUE(m.interacting[1].weak);
  const MetricsReport report = AggregateMetrics({m});
  EXPECT_EQ(report.interacting_pairs, 2);
  EXPECT_EQ(report.interacting_unevaluated, 1);
  EXPECT_NEAR(report.IMinFde6All(), 1.0, kTol);  // A alone
}

TEST(EvaluateCachedSceneTest, TargetOnlyPredictionKeepsTheSceneCurated) {
  const CachedSceneEvaluation r = Evaluate(Truth(), Predictions(Perfect(), /*missing=*/{1, 2, 3}));
  ASSERT_TRUE(r.scored);
  EXPECT_EQ(r.actors_unpredicted, 3);
  EXPECT_EQ(r.pairs_unpredicted, 2);
  EXPECT_EQ(r.metrics.num_agents, 1);
  EXPECT_EQ(r.metrics.cam_6, 0);
  EXPECT_TRUE(r.metrics.interactive);
  const MetricsReport report = AggregateMetrics({r.metrics});
  EXPECT_EQ(report.curated.scenes, 1);
  EXPECT_EQ(report.interactive_scenes, 1);
  EXPECT_TRUE(std::isnan(report.IMinFde6All()));  // no interacting agent predicted
}

TEST(EvaluateCachedSceneTest, MissingTargetSkipsTheScene) {
  const CachedSceneEvaluation r = Evaluate(Truth(), Predictions(Perfect(), /*missing=*/{0}));
  EXPECT_FALSE(r.scored);
  EXPECT_EQ(r.skip_reason, "s1: no prediction for the target track 'T'");
}

TEST(EvaluateCachedSceneTest, UnlabeledSceneHasNoInteractiveMetrics) {
  const CachedSceneEvaluation r = Evaluate(Truth(/*labels=*/false), Predictions(Perfect()));
  ASSERT_TRUE(r.scored);
  EXPECT_FALSE(r.metrics.labels_available);
  EXPECT_TRUE(r.metrics.interacting.empty());
  const MetricsReport report = AggregateMetrics({r.metrics});
  EXPECT_FALSE(report.labels_available());
  EXPECT_TRUE(std::isnan(report.IMinFde6All()));
  EXPECT_EQ(report.all.scenes, 1);
}

TEST(EvaluateCachedSceneTest, RejectsInvalidPredictions) {
  std::vector<RowPrediction> rows = Predictions(Perfect());
  rows[1].probabilities = {0.5, 0.5};  // two probabilities, one mode
  CachedSceneEvaluation result;
  std::string error;
  EXPECT_FALSE(
      EvaluateCachedScene(Truth(), std::move(rows), SceneMetricsOptions(), &result, &error));
  EXPECT_NE(error.find("s1: "), std::string::npos) << error;
  EXPECT_NE(error.find("'A'"), std::string::npos) << error;
}

TEST(BuildCachedSceneForecastTest, AgentsInRowOrderWithLabelsOfPredictedAgents) {
  SceneForecast forecast;
  std::vector<int> agent_row;
  std::string error;
  ASSERT_TRUE(
      BuildCachedSceneForecast(Truth(), Predictions(Perfect(), {2}), &forecast, &agent_row, &error))
      << error;
  EXPECT_EQ(agent_row, (std::vector<int>{0, 1, 3}));
  ASSERT_EQ(forecast.agents.size(), 3u);
  EXPECT_EQ(forecast.agents[2].track_id, "C");
  EXPECT_EQ(forecast.target, 0);
  EXPECT_EQ(forecast.interacting, (std::vector<int>{1}));
  EXPECT_EQ(forecast.interacting_weak, (std::vector<bool>{false}));
  EXPECT_TRUE(forecast.interactive);
  EXPECT_TRUE(ValidateSceneForecast(forecast, &error)) << error;

  // Neither interacting agent predicted: the forecast alone is not
  // interactive (its contract); EvaluateCachedScene restores the class.
  ASSERT_TRUE(BuildCachedSceneForecast(Truth(), Predictions(Perfect(), {1, 2}), &forecast, nullptr,
                                       &error));
  EXPECT_FALSE(forecast.interactive);
  EXPECT_TRUE(forecast.labels_available);
  EXPECT_TRUE(ValidateSceneForecast(forecast, &error)) << error;
}

}  // namespace
}  // namespace ssli::metrics
