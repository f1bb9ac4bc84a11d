// HighlightInteractingAgents (`ssli render --interacting`) on the real
// Argoverse scenes, map-free: the highlighted ids are exactly the kept
// candidates of LabelScene, the title names intent and count, and earlier
// highlights stay.
#include "interact/interacting_agents_svg.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "interact/label_classes.h"
#include "interact/scene_labels.h"
#include "io/argoverse_csv.h"

namespace ssli::interact {
namespace {

TEST(InteractingAgentsSvgTest, HighlightsTheKeptCandidates) {
  int scenes_with_kept_pairs = 0;
  for (const char* name : {"2645", "3700", "3828", "3861", "4791"}) {
    io::Scene scene;
    std::string error;
    ASSERT_TRUE(io::ReadArgoverseCsv(
        std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/data/" + name + ".csv", &scene,
        &error))
        << error;
    SceneLabels labels;
    ASSERT_TRUE(LabelScene(scene, nullptr, LabelOptions(), &labels, &error)) << error;
    std::set<std::string> kept = {"earlier"};
    for (const CandidateLabel& c : labels.candidates)
      if (c.kept) kept.insert(scene.tracks[c.track_index].id);

    io::SceneSvgOptions svg;
    svg.highlight.insert("earlier");
    ASSERT_TRUE(HighlightInteractingAgents(scene, nullptr, LabelOptions(), &svg, &error)) << error;
    EXPECT_EQ(svg.highlight, kept) << name;
    EXPECT_EQ(svg.title, "scene " + std::string(name) + " (" + scene.city + "), intent " +
                             IntentName(labels.intent) + ", " + std::to_string(labels.num_kept) +
                             " interacting");
    scenes_with_kept_pairs += labels.num_kept > 0;
  }
  EXPECT_EQ(scenes_with_kept_pairs, 4);  // 2645 has no kept pair (labeling_collector_test)
}

}  // namespace
}  // namespace ssli::interact
