#include "metrics/eval_predictions_stream.h"

#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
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

// The page-cache pages of [0, bytes) of `path` that are dirty (not yet handed
// to writeback), by Linux's cachestat (6.5 and later; Debian 12's headers
// lack it); -1 where the kernel has no cachestat.
int64_t DirtyPages(const std::string& path, int64_t bytes) {
  struct {
    uint64_t off, len;
  } range = {0, static_cast<uint64_t>(bytes)};
  struct {
    uint64_t nr_cache, nr_dirty, nr_writeback, nr_evicted, nr_recently_evicted;
  } stat = {};
  constexpr long kCachestat = 451;  // x86-64
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return -1;
  const long rc = ::syscall(kCachestat, fd, &range, &stat, 0);
  ::close(fd);
  return rc == 0 ? static_cast<int64_t>(stat.nr_dirty) : -1;
}

TEST(PredictionsCsvStreamTest, AppendedBytesAreHandedToWritebackEveryWritebackBytes) {
  const std::string path = ScratchPath("predictions.csv");
  const std::string tmp = io::TemporaryPathFor(path);
  const std::string rows(int64_t{2} << 20, 'x');
  std::string error;
  {
    // The default interval (64 MiB) is not reached: the 2 MiB stay dirty
    // (the kernel's own flusher waits 30 s for a file this fresh).
    PredictionsCsvStream stream;
    ASSERT_TRUE(stream.Open(path, &error)) << error;
    ASSERT_TRUE(stream.Append(rows, &error)) << error;
    const int64_t dirty = DirtyPages(tmp, rows.size());
    if (dirty < 0) GTEST_SKIP() << "no cachestat on this kernel (Linux >= 6.5)";
    EXPECT_GT(dirty, 0);
  }
  PredictionsCsvStream stream(/*writeback_bytes=*/int64_t{1} << 20);
  ASSERT_TRUE(stream.Open(path, &error)) << error;
  ASSERT_TRUE(stream.Append(rows, &error)) << error;
  EXPECT_EQ(DirtyPages(tmp, rows.size()), 0);
  ASSERT_TRUE(stream.Finish(&error)) << error;
  std::string text;
  ASSERT_TRUE(io::ReadFileToString(path, &text, &error));
  EXPECT_EQ(text.size(), text.find('\n') + 1 + rows.size());  // the header, then every byte
  EXPECT_EQ(text.substr(text.size() - rows.size()), rows);
}

}  // namespace
}  // namespace ssli::metrics
