// The text of `ssli inspect` (io/scene_summary.h) on the real Argoverse scene
// 2645 (map-free), with the counts taken from the CSV by a separate reading
// of its rows; and the lookup of cache records by name and by index.
#include "io/scene_summary.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "io/argoverse_csv.h"
#include "io/cache_builder.h"

namespace ssli::io {
namespace {

namespace fs = std::filesystem;

const std::string kScene = std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/data/2645.csv";

// Distinct TRACK_IDs, and those with a row at the 20th distinct timestamp.
void CountTracks(const std::string& path, int* tracks, int* at_step_19) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::set<std::string> ids;
  std::set<double> timestamps;
  std::vector<std::pair<double, std::string>> rows;  // (timestamp, id)
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string t, id;
    std::getline(fields, t, ',');
    std::getline(fields, id, ',');
    ids.insert(id);
    timestamps.insert(std::stod(t));
    rows.emplace_back(std::stod(t), id);
  }
  const double t19 = *std::next(timestamps.begin(), 19);
  std::set<std::string> now;
  for (const auto& [t, id] : rows)
    if (t == t19) now.insert(id);
  *tracks = static_cast<int>(ids.size());
  *at_step_19 = static_cast<int>(now.size());
}

TEST(SceneSummaryTest, DescribesTheFileAndItsTensors) {
  Scene scene;
  std::string error;
  ASSERT_TRUE(ReadArgoverseCsv(kScene, &scene, &error)) << error;
  int tracks = 0, at_19 = 0;
  CountTracks(kScene, &tracks, &at_19);
  const std::string file = DescribeSceneFile("2645.csv", scene, nullptr);
  EXPECT_EQ(file.rfind("file 2645.csv: " + std::to_string(tracks) + " tracks (" +
                           std::to_string(at_19) + " observed at step 19), 4.9",
                       0),
            0u)
      << file;
  EXPECT_EQ(file.find("map:"), std::string::npos);  // map-free

  SceneTensors t;
  ASSERT_TRUE(PreprocessScene(scene, nullptr, PreprocessOptions(), &t, &error)) << error;
  const std::string text = DescribeSceneTensors(t);
  EXPECT_EQ(text.rfind("scene 2645  city MIA\n", 0), 0u) << text;
  EXPECT_NE(text.find("  actors " + std::to_string(t.num_actors()) + " "), std::string::npos);
  EXPECT_NE(text.find("  lanes 0  lane nodes 0  left edges 0  right edges 0\n"), std::string::npos)
      << text;
  // One row per dilation after the header.
  EXPECT_NE(text.find("  hops            pre        suc\n"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5 + kNumDilations);
}

TEST(SceneSummaryTest, FindsCacheRecordsByNameOrIndex) {
  const fs::path dir =
      fs::temp_directory_path() / ("ssli_scene_summary_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  CacheBuildOptions build;
  for (const char* name : {"2645", "3700"})
    build.inputs.push_back(std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/data/" + name +
                           ".csv");
  build.output_path = (dir / "two.cache").string();
  build.show_progress = false;
  CacheBuildSummary summary;
  std::string error;
  ASSERT_TRUE(BuildDatasetCache(build, &summary, &error)) << error;
  DatasetCacheReader reader;
  ASSERT_TRUE(reader.Open(build.output_path, &error)) << error;

  CachedScene scene;
  int index = -1;
  ASSERT_TRUE(FindCachedScene(reader, "3700", &scene, &index, &error)) << error;
  EXPECT_EQ(index, 1);
  EXPECT_EQ(scene.tensors.name, "3700");
  ASSERT_TRUE(FindCachedScene(reader, "0", &scene, &index, &error)) << error;
  EXPECT_EQ(index, 0);
  EXPECT_EQ(scene.tensors.name, "2645");
  EXPECT_FALSE(FindCachedScene(reader, "9999", &scene, &index, &error));
  EXPECT_EQ(error, "no scene '9999' in " + build.output_path);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ssli::io
