// LabelDataset (what `ssli label` runs) on the five real Argoverse files
// (map-free) plus the argoverse-api fixture with 2 timestamps: the cache,
// its metadata, label_report.json and the pair table are written, with the
// totals of labeling_collector_test.cc (sums over the independent reference
// table of argoverse_sample_test.cc).
#include "interact/dataset_labeling.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/dataset_cache.h"
#include "tests/interact/argoverse_sample_dir.h"

namespace ssli::interact {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class DatasetLabelingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ssli_dataset_labeling_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    testing::CopyArgoverseSample(dir_ / "scenes");
    std::string error;
    options_.inputs = io::ListSceneFiles((dir_ / "scenes").string(), &error);
    options_.cache_path = (dir_ / "dataset.cache").string();
    options_.report_path = (dir_ / "label_report.json").string();
    options_.show_progress = false;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  DatasetLabelingOptions options_;
};

TEST_F(DatasetLabelingTest, WritesCacheReportAndPairTable) {
  options_.pairs_path = (dir_ / "pairs.csv").string();
  options_.selection = SceneSelection::kInteractive;
  DatasetLabelingResult result;
  std::string error;
  ASSERT_TRUE(LabelDataset(options_, &result, &error)) << error;
  // 4 of the 5 readable scenes have a kept pair (2645 has none).
  EXPECT_EQ(result.build.scenes_read, 6);
  EXPECT_EQ(result.build.scenes_written, 4);
  EXPECT_EQ(result.report.interactive, 4);
  EXPECT_EQ(result.report.non_interactive, 1);
  EXPECT_EQ(result.report.pairs_kept, 7);

  io::DatasetCacheReader reader;
  ASSERT_TRUE(reader.Open(options_.cache_path, &error)) << error;
  EXPECT_EQ(reader.size(), 4);
  EXPECT_EQ(reader.metadata(), R"({"frame":"robust","map":"","labels":1,"select":"interactive"})");
  const nlohmann::json report = nlohmann::json::parse(Slurp(options_.report_path));
  EXPECT_EQ(report["pairs_kept"], 7);
  EXPECT_EQ(report["candidates"], 53);  // 11 + 15 + 14 + 2 + 11
  // Header plus one row per candidate of the labeled scenes.
  const std::string pairs = Slurp(options_.pairs_path);
  EXPECT_EQ(std::count(pairs.begin(), pairs.end(), '\n'), 1 + 53);
}

TEST_F(DatasetLabelingTest, MetadataNamesFrameMapAndSelection) {
  options_.frame_mode = io::FrameMode::kPaper;
  options_.map = "maps/a \"b\"";
  options_.selection = SceneSelection::kNonInteractive;
  EXPECT_EQ(LabeledCacheMetadata(options_),
            R"({"frame":"paper","map":"maps/a \"b\"","labels":1,"select":"non_interactive"})");
}

TEST_F(DatasetLabelingTest, EveryInputSkippedWritesNothing) {
  options_.inputs = {(dir_ / "scenes" / "0.csv").string()};  // 2 timestamps: skipped
  DatasetLabelingResult result;
  std::string error;
  EXPECT_FALSE(LabelDataset(options_, &result, &error));
  EXPECT_EQ(result.build.scenes_read, 1);
  EXPECT_FALSE(fs::exists(options_.cache_path));
  EXPECT_FALSE(fs::exists(options_.report_path));
}

TEST_F(DatasetLabelingTest, InvalidOptionsAreRefusedBeforeAnyWork) {
  std::string error;
  DatasetLabelingOptions o = options_;
  o.threads = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("threads"), std::string::npos);
  o = options_;
  o.report_path.clear();
  EXPECT_FALSE(o.IsValid(&error));
  o = options_;
  o.pairs_path = (dir_ / "no_such_dir" / "pairs.csv").string();
  DatasetLabelingResult result;
  EXPECT_FALSE(LabelDataset(o, &result, &error));
  EXPECT_NE(error.find("no_such_dir"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(options_.cache_path));
}

}  // namespace
}  // namespace ssli::interact
