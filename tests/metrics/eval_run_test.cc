#include "metrics/eval_run.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "metrics/argoverse_h5.h"
#include "tests/metrics/eval_test_scene.h"
#include "tests/metrics/test_forecasts.h"

namespace ssli::metrics {
namespace {

using testing::EvalScene;
using testing::EvalSceneShifted;
using testing::kEvalSceneRows;
using testing::ScratchPath;

constexpr double kTol = 1e-9;
const char* const kTracks[kEvalSceneRows] = {"T", "A", "B", "C"};

// A cache of three copies of the test scene, named "1", "2", "3".
std::string WriteCache() {
  const std::string path = ScratchPath("eval.cache");
  io::DatasetCacheWriter writer;
  std::string error;
  EXPECT_TRUE(writer.Open(path, "{}", &error)) << error;
  for (const char* name : {"1", "2", "3"}) EXPECT_TRUE(writer.Append(EvalScene(name), &error));
  EXPECT_TRUE(writer.Finish(&error)) << error;
  return path;
}

TrackPrediction Track(const std::string& scene, int row, const Eigen::Vector2d& shift) {
  TrackPrediction t;
  t.scene = scene;
  t.track = kTracks[row];
  // Two modes: the shifted truth (p 0.75) and a far one (p 0.25).
  t.modes = {EvalSceneShifted(row, shift), EvalSceneShifted(row, {40.0, 40.0})};
  t.probabilities = {0.75, 0.25};
  return t;
}

// Record 0: every actor perfect. Record 1: target 3 m off, others perfect.
// Record 2: only A predicted (no target: skipped).
std::vector<RecordPredictions> Inputs() {
  std::vector<RecordPredictions> in(3);
  for (int r = 0; r < kEvalSceneRows; ++r) {
    in[0].tracks.push_back(Track("1", r, {0.0, 0.0}));
    in[1].tracks.push_back(
        Track("2", r, r == 0 ? Eigen::Vector2d(3.0, 0.0) : Eigen::Vector2d(0, 0)));
  }
  in[2].tracks.push_back(Track("3", 1, {0.0, 0.0}));
  for (int i = 0; i < 3; ++i) in[i].record = i;
  return in;
}

EvalOptions Options(const std::string& cache, const std::string& out, int threads = 2) {
  EvalOptions o;
  o.cache_path = cache;
  o.out_dir = out;
  o.threads = threads;
  o.progress = false;
  return o;
}

nlohmann::json ReadJson(const std::string& path) {
  std::string text, error;
  EXPECT_TRUE(io::ReadFileToString(path, &text, &error)) << error;
  return nlohmann::json::parse(text);
}

EvalSummary RunModelPath(const std::string& cache, const std::string& out, int threads = 2,
                         bool h5 = false) {
  EvalOptions options = Options(cache, out, threads);
  options.write_h5 = h5;
  CacheEvaluation evaluation;
  std::string error;
  EvalSummary summary;
  EXPECT_TRUE(evaluation.Open(options, &error)) << error;
  std::vector<RecordPredictions> in = Inputs();
  // In two calls, as a model streams them.
  EXPECT_TRUE(evaluation.AddScenes({in[0]}, &error)) << error;
  EXPECT_TRUE(evaluation.AddScenes({in[1], in[2]}, &error)) << error;
  EXPECT_TRUE(evaluation.Finish(&summary, &error)) << error;
  return summary;
}

TEST(CacheEvaluationTest, WritesMetricsJsonWithTheRequiredKeys) {
  const std::string cache = WriteCache();
  const std::string out = ScratchPath("out");
  const EvalSummary summary = RunModelPath(cache, out);
  EXPECT_EQ(summary.cache_scenes, 3);
  EXPECT_EQ(summary.scenes_given, 3);
  EXPECT_EQ(summary.scenes_skipped, 1);
  ASSERT_EQ(summary.skipped.size(), 1u);
  EXPECT_EQ(summary.skipped[0], "3: no prediction for the target track 'T'");
  EXPECT_EQ(summary.report.scenes, 2);

  const nlohmann::json j = ReadJson(out + "/metrics.json");
  for (const char* key :
       {"minADE_1", "minFDE_1", "MR_1", "minADE_6", "minFDE_6", "MR_6", "brier_minFDE_6",
        "i_minFDE_6_all", "i_minFDE_6_strong", "ni_minFDE_6", "CAM_1", "CAM_6"})
    EXPECT_TRUE(j.contains(key)) << key;
  // Targets: 0 m and 3 m (mode 0 is the most probable and the best).
  EXPECT_NEAR(j["minFDE_6"].get<double>(), 1.5, kTol);
  EXPECT_NEAR(j["minFDE_1"].get<double>(), 1.5, kTol);
  EXPECT_NEAR(j["minADE_6"].get<double>(), 1.5, kTol);
  EXPECT_DOUBLE_EQ(j["MR_6"].get<double>(), 0.5);
  // brier = minFDE + (1 - 0.75)^2 per target.
  EXPECT_NEAR(j["brier_minFDE_6"].get<double>(), 1.5 + 0.0625, kTol);
  EXPECT_NEAR(j["i_minFDE_6_all"].get<double>(), 0.0, kTol);
  EXPECT_NEAR(j["i_minFDE_6_strong"].get<double>(), 0.0, kTol);
  EXPECT_TRUE(j["ni_minFDE_6"].is_null());  // every scene is interactive
  EXPECT_DOUBLE_EQ(j["CAM_6"].get<double>(), 0.0);
  for (const char* key : {"minFDE_6", "MR_6", "CAM_1", "CAM_6"})
    EXPECT_TRUE(j["curated"].contains(key)) << key;
  EXPECT_NEAR(j["curated"]["minFDE_6"].get<double>(), 1.5, kTol);
  EXPECT_EQ(j["curated"]["scenes"], 2);
  EXPECT_EQ(j["counts"]["scenes"], 2);
  EXPECT_EQ(j["counts"]["agents"], 8);
  EXPECT_EQ(j["counts"]["pairs"], 4);
  EXPECT_EQ(j["eval"]["scenes_skipped"], 1);
  EXPECT_EQ(j["scenes"].size(), 2u);
  // Per agent class: every row is a car; 8 agents, one of them (record 1's
  // target) 3 m off and a miss; B's future ends at step 12 in both scenes.
  ASSERT_EQ(j["per_class"].size(), 1u);
  for (const nlohmann::json* car : {&j["per_class"]["car"], &j["curated"]["per_class"]["car"]}) {
    EXPECT_EQ((*car)["agents"]["count"], 8);
    EXPECT_NEAR((*car)["agents"]["minFDE_6"].get<double>(), 3.0 / 8, kTol);
    EXPECT_NEAR((*car)["agents"]["minFDE_1"].get<double>(), 3.0 / 8, kTol);
    EXPECT_DOUBLE_EQ((*car)["agents"]["MR_6"].get<double>(), 1.0 / 8);
    EXPECT_EQ((*car)["targets"]["count"], 2);
    EXPECT_NEAR((*car)["targets"]["minFDE_6"].get<double>(), 1.5, kTol);
    EXPECT_EQ((*car)["partial_future"], 2);
    EXPECT_EQ((*car)["unevaluated"], 0);
  }
  EXPECT_NE(summary.per_class_table.find("Per agent class"), std::string::npos);
  EXPECT_NE(summary.per_class_table.find("car"), std::string::npos);
}

TEST(CacheEvaluationTest, PredictionsCsvHoldsEveryTrackGiven) {
  const std::string cache = WriteCache();
  const std::string out = ScratchPath("out");
  RunModelPath(cache, out);
  std::vector<TrackPrediction> read;
  std::string error;
  ASSERT_TRUE(ReadPredictionsCsv(out + "/predictions.csv", &read, &error)) << error;
  std::vector<TrackPrediction> expected;
  for (const RecordPredictions& r : Inputs())
    expected.insert(expected.end(), r.tracks.begin(), r.tracks.end());
  ASSERT_EQ(read.size(), expected.size());  // 4 + 4 + 1, the skipped scene's track too
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].scene, expected[i].scene);
    EXPECT_EQ(read[i].track, expected[i].track);
    EXPECT_EQ(read[i].probabilities, expected[i].probabilities);
    EXPECT_EQ(read[i].modes, expected[i].modes);  // exact round trip
  }
}

TEST(CacheEvaluationTest, HdfFileHasTheScoredTargets) {
  const std::string cache = WriteCache();
  const std::string out = ScratchPath("out");
  const EvalSummary summary = RunModelPath(cache, out, 2, /*h5=*/true);
  std::vector<CompetitionForecast> forecasts;
  std::string error;
  ASSERT_TRUE(ReadArgoverseForecastingH5(out + "/argoverse_forecasting.h5", &forecasts, &error))
      << error;
  ASSERT_EQ(forecasts.size(), 2u);  // scene 3 has no target prediction
  EXPECT_EQ(forecasts[0].seq_id, 1);
  EXPECT_EQ(forecasts[1].seq_id, 2);
  ASSERT_EQ(forecasts[1].modes.size(), 2u);
  // Target of scene 2, mode 0, step 1: city (100, 51) moved by (3, 0).
  EXPECT_NEAR(forecasts[1].modes[0][0].x(), 103.0, 1e-4);
  EXPECT_NEAR(forecasts[1].modes[0][0].y(), 51.0, 1e-4);
  EXPECT_EQ(forecasts[1].probabilities, (std::vector<double>{0.75, 0.25}));
}

TEST(CacheEvaluationTest, HdfFileNeedsIntegerSceneNames) {
  const std::string cache = ScratchPath("named.cache");
  io::DatasetCacheWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(cache, "{}", &error)) << error;
  ASSERT_TRUE(writer.Append(EvalScene("north"), &error)) << error;
  ASSERT_TRUE(writer.Finish(&error)) << error;
  EvalOptions options = Options(cache, ScratchPath("out"));
  options.write_h5 = true;
  CacheEvaluation evaluation;
  ASSERT_TRUE(evaluation.Open(options, &error)) << error;
  RecordPredictions in;
  in.record = 0;
  for (int r = 0; r < kEvalSceneRows; ++r) in.tracks.push_back(Track("north", r, {0.0, 0.0}));
  ASSERT_TRUE(evaluation.AddScenes({in}, &error)) << error;
  EvalSummary summary;
  EXPECT_FALSE(evaluation.Finish(&summary, &error));
  EXPECT_NE(error.find("argoverse_forecasting.h5: scene 'north': not an integer"),
            std::string::npos)
      << error;
  EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/metrics.json"));
}

TEST(CacheEvaluationTest, ResultsDoNotDependOnTheThreadCount) {
  const std::string cache = WriteCache();
  const std::string out1 = ScratchPath("out1"), out3 = ScratchPath("out3");
  RunModelPath(cache, out1, 1);
  RunModelPath(cache, out3, 3);
  nlohmann::json a = ReadJson(out1 + "/metrics.json"), b = ReadJson(out3 + "/metrics.json");
  a.erase("eval");
  b.erase("eval");
  EXPECT_EQ(a, b);
  std::string csv1, csv3, error;
  ASSERT_TRUE(io::ReadFileToString(out1 + "/predictions.csv", &csv1, &error));
  ASSERT_TRUE(io::ReadFileToString(out3 + "/predictions.csv", &csv3, &error));
  EXPECT_EQ(csv1, csv3);
}

TEST(CacheEvaluationTest, RejectsARecordGivenTwiceOrOutOfRange) {
  const std::string cache = WriteCache();
  CacheEvaluation evaluation;
  std::string error;
  ASSERT_TRUE(evaluation.Open(Options(cache, ScratchPath("out")), &error)) << error;
  std::vector<RecordPredictions> in = Inputs();
  ASSERT_TRUE(evaluation.AddScenes({in[0]}, &error)) << error;
  EXPECT_FALSE(evaluation.AddScenes({in[0]}, &error));
  EXPECT_NE(error.find("record 0 given twice"), std::string::npos) << error;
  RecordPredictions far = in[1];
  far.record = 3;
  EXPECT_FALSE(evaluation.AddScenes({far}, &error));
  EXPECT_NE(error.find("record 3 outside its 3 scenes"), std::string::npos) << error;
}

TEST(CacheEvaluationTest, RejectsATrackPredictedTwice) {
  const std::string cache = WriteCache();
  CacheEvaluation evaluation;
  std::string error;
  ASSERT_TRUE(evaluation.Open(Options(cache, ScratchPath("out")), &error)) << error;
  RecordPredictions in = Inputs()[0];
  in.tracks.push_back(in.tracks[1]);
  EXPECT_FALSE(evaluation.AddScenes({in}, &error));
  EXPECT_NE(error.find("1: track 'A' predicted twice"), std::string::npos) << error;
}

TEST(EvaluatePredictionsOnCacheTest, ScoresAPredictionsFileLikeTheModelPath) {
  const std::string cache = WriteCache();
  const std::string model_out = ScratchPath("model");
  RunModelPath(cache, model_out);

  EvalPredictionsOptions options;
  options.predictions_path = model_out + "/predictions.csv";
  options.eval = Options(cache, ScratchPath("file"));
  EvalSummary summary;
  std::string error;
  ASSERT_TRUE(EvaluatePredictionsOnCache(options, &summary, &error)) << error;
  EXPECT_EQ(summary.scenes_skipped, 1);
  EXPECT_FALSE(std::filesystem::exists(options.eval.out_dir + "/predictions.csv"));
  nlohmann::json a = ReadJson(model_out + "/metrics.json");
  nlohmann::json b = ReadJson(options.eval.out_dir + "/metrics.json");
  a.erase("eval");
  b.erase("eval");
  EXPECT_EQ(a, b);
}

TEST(EvaluatePredictionsOnCacheTest, CountsUnknownScenesIgnoredTracksAndMissingActors) {
  const std::string cache = WriteCache();
  std::vector<TrackPrediction> file;
  file.push_back(Track("1", 0, {0.0, 0.0}));  // scene 1: target and A only
  file.push_back(Track("1", 1, {0.0, 0.0}));
  TrackPrediction stranger = Track("1", 3, {0.0, 0.0});
  stranger.track = "Z";  // not an actor row of scene 1
  file.push_back(stranger);
  file.push_back(Track("2", 0, {3.0, 0.0}));   // scene 2: target only
  file.push_back(Track("99", 0, {0.0, 0.0}));  // not in the cache
  const std::string path = ScratchPath("predictions.csv");
  std::string error;
  ASSERT_TRUE(WritePredictionsCsv(file, path, &error)) << error;

  EvalPredictionsOptions options;
  options.predictions_path = path;
  options.eval = Options(cache, ScratchPath("out"));
  EvalSummary summary;
  ASSERT_TRUE(EvaluatePredictionsOnCache(options, &summary, &error)) << error;
  EXPECT_EQ(summary.report.scenes, 2);
  EXPECT_EQ(summary.scenes_skipped, 1);          // scene 3
  EXPECT_EQ(summary.unknown_scenes, 1);          // scene 99
  EXPECT_EQ(summary.tracks_ignored, 1);          // Z
  EXPECT_EQ(summary.actors_unpredicted, 2 + 3);  // B, C of scene 1; A, B, C of scene 2
  EXPECT_EQ(summary.pairs_unpredicted, 1 + 2);
  EXPECT_EQ(summary.report.interacting_pairs, 4);        // still counted
  EXPECT_EQ(summary.report.curated.scenes, 2);           // both stay interactive
  EXPECT_NEAR(summary.report.IMinFde6All(), 0.0, kTol);  // A of scene 1
  EXPECT_NEAR(summary.report.all.k6.MinFde(), 1.5, kTol);
  const nlohmann::json j = ReadJson(options.eval.out_dir + "/metrics.json");
  EXPECT_EQ(j["eval"]["unknown_scenes"], 1);
  EXPECT_EQ(j["eval"]["tracks_ignored"], 1);
  EXPECT_EQ(j["eval"]["pairs_unpredicted"], 3);
  EXPECT_EQ(j["counts"]["pairs_unevaluated"], 3);
}

TEST(EvaluatePredictionsOnCacheTest, MalformedFileIsAnErrorWithItsLine) {
  const std::string cache = WriteCache();
  const std::string path = ScratchPath("bad.csv");
  std::string error;
  ASSERT_TRUE(
      io::WriteFileAtomically(path, "scene,track,mode,prob,step,x,y\n1,T,0,1,31,0,0\n", &error));
  EvalPredictionsOptions options;
  options.predictions_path = path;
  options.eval = Options(cache, ScratchPath("out"));
  EvalSummary summary;
  EXPECT_FALSE(EvaluatePredictionsOnCache(options, &summary, &error));
  EXPECT_NE(error.find(path + ":2: step"), std::string::npos) << error;
}

TEST(EvalOptionsTest, RequiresCacheOutputAndThreads) {
  std::string error;
  EvalOptions o = Options("c", "o");
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.threads = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("threads"), std::string::npos);
  o = Options("", "o");
  EXPECT_FALSE(o.IsValid(&error));
  o = Options("c", "");
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace ssli::metrics
