// `ssli label`'s library path end to end on the five real Argoverse files
// (map-free) plus the argoverse-api fixture with 2 timestamps: the cache
// builder with the labeling processor, the report, the pair table and the
// cached interaction sections. Expected totals are sums over the reference
// table of argoverse_sample_test.cc (independent labeler).
#include "interact/labeling_collector.h"

#include <unistd.h>

#include <filesystem>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "interact/interaction_section.h"
#include "io/dataset_cache.h"

namespace ssli::interact {
namespace {

namespace fs = std::filesystem;

class LabelingCollectorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ssli_label_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scenes");
    const fs::path data = fs::path(SSLI_TEST_DATA_DIR) / "argoverse_sample";
    for (const char* name : {"2645", "3700", "3828", "3861", "4791"})
      fs::copy_file(data / "data" / (std::string(name) + ".csv"),
                    dir_ / "scenes" / (std::string(name) + ".csv"));
    fs::copy_file(data / "api_fixture_0.csv", dir_ / "scenes" / "0.csv");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(LabelingCollectorTest, LabelsCachesAndReports) {
  LabelingCollector collector(LabelOptions(), /*collect_pairs=*/true);
  io::CacheBuildOptions build;
  std::string error;
  build.inputs = io::ListSceneFiles((dir_ / "scenes").string(), &error);
  ASSERT_EQ(build.inputs.size(), 6u) << error;
  build.output_path = (dir_ / "labels.cache").string();
  build.jobs = 2;
  build.show_progress = false;
  build.processor = collector.Processor();
  io::CacheBuildSummary summary;
  ASSERT_TRUE(io::BuildDatasetCache(build, &summary, &error)) << error;
  EXPECT_EQ(summary.scenes_written, 5);

  const LabelReport report = collector.Report(summary);
  EXPECT_EQ(report.scenes_read, 6);
  EXPECT_EQ(report.scenes_skipped, (std::map<std::string, int64_t>{{"wrong_step_count", 1}}));
  EXPECT_EQ(report.interactive, 4);  // 2645 has no kept pair
  EXPECT_EQ(report.non_interactive, 1);
  EXPECT_EQ(report.candidates, 53);  // 11 + 15 + 14 + 2 + 11
  EXPECT_EQ(report.pairs_kept, 7);
  EXPECT_EQ(report.pairs_dropped_oncoming, 0);
  EXPECT_EQ(report.intent_hist[int(Intent::kStraight)], 3);
  EXPECT_EQ(report.intent_hist[int(Intent::kLaneChange)], 1);
  EXPECT_EQ(report.intent_hist[int(Intent::kRightTurn)], 1);
  EXPECT_EQ(report.cd_hist, (std::array<int64_t, 4>{3, 2, 1, 1}));
  EXPECT_EQ(report.dm_hist, (std::array<int64_t, 3>{3, 4, 0}));
  EXPECT_EQ(report.ti_hist, (std::array<int64_t, 5>{2, 2, 0, 0, 3}));
  EXPECT_EQ(report.rg_count, 7);
  EXPECT_NEAR(report.RgMean(), 11.183853770114284, 1e-9);
  EXPECT_NEAR(report.RgStd(), 7.172943053858991, 1e-9);

  // The JSON carries the keys of docs/design.md §4 with the same numbers.
  const nlohmann::json j = nlohmann::json::parse(report.ToJson());
  for (const char* key : {"scenes_read", "scenes_skipped", "interactive", "non_interactive",
                          "candidates", "pairs_kept", "pairs_dropped_oncoming", "intent_hist",
                          "cd_hist", "dm_hist", "ti_hist", "rg_mean", "rg_std", "seconds"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["scenes_skipped"]["wrong_step_count"], 1);
  EXPECT_EQ(j["intent_hist"]["Lane-change"], 1);
  EXPECT_EQ(j["intent_hist"]["Left-turn-waiting"], 0);
  EXPECT_EQ(j["cd_hist"]["<=5"], 3);
  EXPECT_EQ(j["dm_hist"]["closing"], 4);
  EXPECT_EQ(j["ti_hist"]["weak"], 3);
  EXPECT_NEAR(j["rg_mean"].get<double>(), 11.183853770114284, 1e-9);

  // Pair table: header + 53 rows, scenes in input order (0.csv skipped).
  const std::string csv = collector.PairTable(build.inputs);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 54);
  EXPECT_EQ(csv.rfind("scene,target,other,d_min,oncoming,kept,intent,rg,cd,dm,ti\n2645,", 0), 0u);
  EXPECT_NE(csv.find("\n3861,00000000-0000-0000-0000-000000042732,"
                     "00000000-0000-0000-0000-000000043093,0.3854,0,1,Straight,3.1656,0,0,1\n"),
            std::string::npos);

  // Every cached scene has its section; its pairs point at actor rows with
  // the candidate's TRACK_ID.
  io::DatasetCacheReader reader;
  ASSERT_TRUE(reader.Open(build.output_path, &error)) << error;
  ASSERT_EQ(reader.size(), 5);
  int kept = 0, interactive = 0;
  for (int i = 0; i < reader.size(); ++i) {
    io::CachedScene cached;
    ASSERT_TRUE(reader.Read(i, &cached, &error)) << error;
    ASSERT_TRUE(cached.sections.count(io::kSectionInteractionLabels));
    InteractionSection section;
    ASSERT_TRUE(
        DecodeInteractionSection(cached.sections[io::kSectionInteractionLabels], &section, &error))
        << error;
    interactive += section.interactive;
    for (const InteractionPair& p : section.pairs) {
      ASSERT_GE(p.actor, 1);
      ASSERT_LT(p.actor, cached.tensors.num_actors());
      kept += p.kept;
    }
    if (cached.tensors.name == "3861") {
      ASSERT_EQ(section.pairs.size(), 2u);
      EXPECT_EQ(section.intent, Intent::kStraight);
      const InteractionPair& p = section.pairs[1];
      EXPECT_EQ(cached.tensors.track_id[p.actor], "00000000-0000-0000-0000-000000043093");
      EXPECT_NEAR(p.d_min, 0.3854192056, 1e-9);
      EXPECT_EQ(p.labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
                Interaction::kCloseFollow);
    }
  }
  EXPECT_EQ(kept, 7);
  EXPECT_EQ(interactive, 4);
}

// --select: the curated (interactive) and the non-interactive caches split
// the labeled scenes; 2645 is the one sample without a kept pair (see the
// test above), the fixture file 0.csv is skipped for its step count.
TEST_F(LabelingCollectorTest, SelectionSplitsInteractiveFromNonInteractive) {
  std::map<SceneSelection, std::vector<std::string>> names;
  for (SceneSelection selection : {SceneSelection::kInteractive, SceneSelection::kNonInteractive}) {
    LabelingCollector collector(LabelOptions(), /*collect_pairs=*/false, selection);
    io::CacheBuildOptions build;
    std::string error;
    build.inputs = io::ListSceneFiles((dir_ / "scenes").string(), &error);
    build.output_path = (dir_ / "selected.cache").string();
    build.show_progress = false;
    build.processor = collector.Processor();
    io::CacheBuildSummary summary;
    ASSERT_TRUE(io::BuildDatasetCache(build, &summary, &error)) << error;
    const bool want_interactive = selection == SceneSelection::kInteractive;
    EXPECT_EQ(summary.scenes_written, want_interactive ? 4 : 1);
    EXPECT_EQ(summary.skipped.at(want_interactive ? "deselected_non_interactive"
                                                  : "deselected_interactive"),
              want_interactive ? 1 : 4);
    // Only the real problem keeps a message.
    ASSERT_EQ(summary.errors.size(), 1u);
    EXPECT_NE(summary.errors[0].find("0.csv"), std::string::npos) << summary.errors[0];
    // The report still counts every labeled scene.
    const LabelReport report = collector.Report(summary);
    EXPECT_EQ(report.interactive, 4);
    EXPECT_EQ(report.non_interactive, 1);

    io::DatasetCacheReader reader;
    ASSERT_TRUE(reader.Open(build.output_path, &error)) << error;
    for (int i = 0; i < reader.size(); ++i) {
      io::CachedScene cached;
      ASSERT_TRUE(reader.Read(i, &cached, &error)) << error;
      InteractionSection section;
      ASSERT_TRUE(DecodeInteractionSection(cached.sections[io::kSectionInteractionLabels], &section,
                                           &error));
      EXPECT_EQ(section.interactive, want_interactive) << cached.tensors.name;
      names[selection].push_back(cached.tensors.name);
    }
  }
  EXPECT_EQ(names[SceneSelection::kNonInteractive], std::vector<std::string>{"2645"});
  EXPECT_EQ(names[SceneSelection::kInteractive],
            (std::vector<std::string>{"3700", "3828", "3861", "4791"}));
}

TEST(SceneSelection, ParsesTheFlagNames) {
  SceneSelection s = SceneSelection::kAll;
  ASSERT_TRUE(ParseSceneSelection("interactive", &s));
  EXPECT_EQ(s, SceneSelection::kInteractive);
  ASSERT_TRUE(ParseSceneSelection("non_interactive", &s));
  EXPECT_EQ(s, SceneSelection::kNonInteractive);
  ASSERT_TRUE(ParseSceneSelection("all", &s));
  EXPECT_EQ(s, SceneSelection::kAll);
  EXPECT_FALSE(ParseSceneSelection("curated", &s));
}

}  // namespace
}  // namespace ssli::interact
