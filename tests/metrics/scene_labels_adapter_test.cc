#include "metrics/scene_labels_adapter.h"

#include <gtest/gtest.h>

namespace ssli::metrics {
namespace {

// Tracks t0 (AGENT), t1, t2, t3; the forecast predicts t3, t0, t1 (not t2).
io::Scene FourTracks() {
  io::Scene s;
  s.name = std::string("s");  // not = "s": GCC 12 false -Wrestrict
  for (const char* id : {"t0", "t1", "t2", "t3"}) {
    io::Track t;
    t.id = id;
    s.tracks.push_back(t);
  }
  s.target_index = 0;
  return s;
}

SceneForecast Predicted(const std::vector<std::string>& ids, int target) {
  SceneForecast f;
  f.name = std::string("s");
  for (const std::string& id : ids) {
    AgentForecast a;
    a.track_id = id;
    f.agents.push_back(a);
  }
  f.target = target;
  return f;
}

interact::CandidateLabel Candidate(int track, bool kept, bool ti_valid, interact::Interaction ti) {
  interact::CandidateLabel c;
  c.track_index = track;
  c.kept = kept;
  c.labels[interact::PretextTask::kTypeOfInteraction].valid = ti_valid;
  c.labels[interact::PretextTask::kTypeOfInteraction].value = static_cast<int>(ti);
  return c;
}

TEST(AttachSceneLabelsTest, MapsKeptCandidatesToAgentsByTrackId) {
  interact::SceneLabels labels;
  labels.target_index = 0;
  labels.candidates = {
      Candidate(1, true, true, interact::Interaction::kCloseLead),
      Candidate(2, false, false, interact::Interaction::kWeak),  // dropped: no prediction needed
      Candidate(3, true, true, interact::Interaction::kWeak)};
  SceneForecast f = Predicted({"t3", "t0", "t1"}, 1);
  std::string error;
  ASSERT_TRUE(AttachSceneLabels(FourTracks(), labels, &f, &error)) << error;
  EXPECT_TRUE(f.labels_available);
  EXPECT_TRUE(f.interactive);
  EXPECT_EQ(f.interacting, (std::vector<int>{2, 0}));  // t1 is agent 2, t3 agent 0
  EXPECT_EQ(f.interacting_weak, (std::vector<bool>{false, true}));
}

TEST(AttachSceneLabelsTest, NoKeptCandidateIsNonInteractiveAndMissingTiIsWeak) {
  interact::SceneLabels labels;
  labels.target_index = 0;
  labels.candidates = {Candidate(1, false, false, interact::Interaction::kWeak)};
  SceneForecast f = Predicted({"t0", "t1"}, 0);
  std::string error;
  ASSERT_TRUE(AttachSceneLabels(FourTracks(), labels, &f, &error)) << error;
  EXPECT_TRUE(f.labels_available);
  EXPECT_FALSE(f.interactive);
  EXPECT_TRUE(f.interacting.empty());

  labels.candidates = {Candidate(1, true, false, interact::Interaction::kCloseFollow)};
  ASSERT_TRUE(AttachSceneLabels(FourTracks(), labels, &f, &error)) << error;
  EXPECT_EQ(f.interacting_weak, (std::vector<bool>{true}));
}

TEST(AttachSceneLabelsTest, RejectsMismatches) {
  interact::SceneLabels labels;
  labels.target_index = 0;
  labels.candidates = {Candidate(2, true, true, interact::Interaction::kCloseLead)};
  SceneForecast f = Predicted({"t0", "t1"}, 0);
  std::string error;
  EXPECT_FALSE(AttachSceneLabels(FourTracks(), labels, &f, &error));
  EXPECT_EQ(error, "s: interacting track 't2' has no prediction");
  labels.target_index = 1;
  EXPECT_FALSE(AttachSceneLabels(FourTracks(), labels, &f, &error));
  labels.target_index = 0;
  f.target = 1;
  labels.candidates.clear();
  EXPECT_FALSE(AttachSceneLabels(FourTracks(), labels, &f, &error));
  EXPECT_EQ(error, "s: the forecast's target is not the labeled target 't0'");
}

}  // namespace
}  // namespace ssli::metrics
