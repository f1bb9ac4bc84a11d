#include "metrics/eval_predictions_stream.h"

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "tests/metrics/test_forecasts.h"

namespace ssli::metrics {
namespace {

using testing::Line;
using testing::ScratchPath;

TrackPrediction Track(const std::string& scene, const std::string& track, double x0) {
  TrackPrediction t;
  t.scene = scene;
  t.track = track;
  // Digits that only a shortest round-trip form keeps.
  t.modes = {Line({x0 + 0.1234567890123, 2.0 / 3.0}, {1.0 / 7.0, 0.25}),
             Line({x0, -1e-7}, {0.0, 1.0})};
  t.probabilities = {0.7, 0.3};
  return t;
}

TEST(PredictionsCsvStreamTest, SceneBySceneRowsReadBackExactly) {
  const std::vector<TrackPrediction> scene1 = {Track("1", "a", 10.0), Track("1", "b", -3.0)};
  const std::vector<TrackPrediction> scene2 = {Track("2", "a", 2345.678)};
  const std::string path = ScratchPath("predictions.csv");
  PredictionsCsvStream stream;
  std::string rows, error;
  ASSERT_TRUE(stream.Open(path, &error)) << error;
  ASSERT_TRUE(AppendPredictionRows(scene1, &rows, &error)) << error;
  ASSERT_TRUE(stream.Append(rows, &error)) << error;
  rows.clear();
  ASSERT_TRUE(AppendPredictionRows(scene2, &rows, &error)) << error;
  ASSERT_TRUE(stream.Append(rows, &error)) << error;
  EXPECT_FALSE(std::filesystem::exists(path));  // only after Finish
  ASSERT_TRUE(stream.Finish(&error)) << error;

  std::vector<TrackPrediction> read;
  ASSERT_TRUE(ReadPredictionsCsv(path, &read, &error)) << error;
  ASSERT_EQ(read.size(), 3u);
  const TrackPrediction* expected[3] = {&scene1[0], &scene1[1], &scene2[0]};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(read[i].scene, expected[i]->scene);
    EXPECT_EQ(read[i].track, expected[i]->track);
    EXPECT_EQ(read[i].modes, expected[i]->modes);
    EXPECT_EQ(read[i].probabilities, expected[i]->probabilities);
  }
  // The same bytes as the one-shot formatter.
  std::string text, one_shot;
  ASSERT_TRUE(io::ReadFileToString(path, &text, &error));
  ASSERT_TRUE(FormatPredictionsCsv({scene1[0], scene1[1], scene2[0]}, &one_shot, &error));
  EXPECT_EQ(text, one_shot);
  // 1 header + 3 tracks x 2 modes x 30 steps.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 3 * 2 * 30);
}

TEST(PredictionsCsvStreamTest, UnfinishedStreamLeavesThePathUntouched) {
  const std::string path = ScratchPath("predictions.csv");
  std::string error;
  ASSERT_TRUE(io::WriteFileAtomically(path, "old\n", &error));
  {
    PredictionsCsvStream stream;
    ASSERT_TRUE(stream.Open(path, &error)) << error;
    ASSERT_TRUE(stream.Append("1,a,0,1,1,0,0\n", &error));
  }
  std::string text;
  ASSERT_TRUE(io::ReadFileToString(path, &text, &error));
  EXPECT_EQ(text, "old\n");
  EXPECT_FALSE(std::filesystem::exists(io::TemporaryPathFor(path)));
}

TEST(AppendPredictionRowsTest, RejectsATrackGivenTwiceAndBadProbabilities) {
  std::string rows, error;
  EXPECT_FALSE(AppendPredictionRows({Track("1", "a", 0.0), Track("1", "a", 1.0)}, &rows, &error));
  EXPECT_EQ(error, "1/a: given twice");
  TrackPrediction bad = Track("1", "b", 0.0);
  bad.probabilities = {0.7, 0.7};
  rows.clear();
  EXPECT_FALSE(AppendPredictionRows({bad}, &rows, &error));
  EXPECT_NE(error.find("1/b: probabilities sum to 1.4"), std::string::npos) << error;
}

TEST(PredictionsCsvStreamTest, UnwritableDirectoryIsAnError) {
  PredictionsCsvStream stream;
  std::string error;
  EXPECT_FALSE(stream.Open("/nonexistent_dir/predictions.csv", &error));
  EXPECT_NE(error.find("/nonexistent_dir/predictions.csv: cannot create"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace ssli::metrics
