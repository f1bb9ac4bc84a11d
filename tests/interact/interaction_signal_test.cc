#include "interact/interaction_signal.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/argoverse_csv.h"

namespace ssli::interact {
namespace {

// Step s at t = 0.1 (s - 19) s.
double T(int s) { return 0.1 * (s - io::kArgoverse1Horizon.now_step()); }

io::Track MakeTrack(const std::string& id, io::ObjectType type,
                    const std::function<Eigen::Vector2d(double)>& position) {
  io::Track track;
  track.id = id;
  track.type = type;
  for (int s = 0; s < io::kArgoverse1Horizon.total_steps(); ++s) {
    track.xy[s] = position(T(s));
    track.valid[s] = true;
  }
  return track;
}

// Target along +x at 10 m/s until t = 0; afterwards `future(t)`.
io::Scene SceneWithTarget(const std::function<double(double)>& future_x) {
  io::Scene scene;
  scene.name = "s";
  scene.city = "X";
  for (int s = 0; s < io::kArgoverse1Horizon.total_steps(); ++s)
    scene.timestamps[s] = 100 + 0.1 * s;
  scene.tracks.push_back(MakeTrack("t", io::ObjectType::kAgent, [&](double t) {
    return Eigen::Vector2d(t <= 0 ? 10 * t : future_x(t), 0);
  }));
  scene.target_index = 0;
  return scene;
}

// The target stops at x = 16, 4 m behind a car stopped 20 m ahead.
io::Scene HeldByStoppedLeader() {
  io::Scene scene = SceneWithTarget([](double t) { return std::min(10 * t, 16.0); });
  scene.tracks.push_back(
      MakeTrack("lead", io::ObjectType::kOthers, [](double) { return Eigen::Vector2d(20, 0.5); }));
  return scene;
}

TEST(InteractionSignalTest, ALoneCruisingTargetIsFreeFlow) {
  const io::Scene scene = SceneWithTarget([](double t) { return 10 * t; });
  const TargetSignal s = MeasureTargetSignal(scene, InteractionSignalOptions{});
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.free_flow_fde, 0, 1e-9);
  EXPECT_NEAR(s.oracle_fde, 0, 1e-9);
  EXPECT_FALSE(s.departs);
  EXPECT_FALSE(s.near);
  EXPECT_FALSE(s.has_leader || s.has_crossing);
}

// Behind a stopped leader: free flow ends at 30 m (FDE 14); the oracle may
// not pass 20 - 6 = 14 m (FDE 2).
TEST(InteractionSignalTest, AStoppedLeaderHoldsTheOracle) {
  const TargetSignal s = MeasureTargetSignal(HeldByStoppedLeader(), InteractionSignalOptions{});
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.free_flow_fde, 14.0, 1e-9);
  EXPECT_NEAR(s.oracle_fde, 2.0, 1e-9);
  EXPECT_TRUE(s.departs);
  EXPECT_TRUE(s.near);  // 4 m from the target's final position
  EXPECT_TRUE(s.has_leader);
  EXPECT_FALSE(s.has_crossing);
}

// An agent crosses the lane band (|y| < 2) at x = 12, moving +y at 5 m/s
// from y = -5.25 at t = 0: inside for t in (0.65, 1.45), i.e. at the steps
// t = 0.7 ... 1.4. The free-flowing oracle is at 6 m at t = 0.6 and may not
// pass 12 - 6 = 6 m while the agent is inside; it resumes at 10 m/s after
// t = 1.4 and ends at 6 + 10 * (3.0 - 1.4) = 22 m, 8 m short of the truth.
// The same scene as six hedged hypotheses (a = -4, -2, -1, 0, 0.5, 1.5 m/s^2
// from 10 m/s over 3 s: 12.5 (stopped at 2.5 s), 21, 25.5, 30, 32.25, 36.75 m)
// against the truth 16 m: the best free one is a = -4 (FDE 3.5). Held at
// 20 - 6 = 14 m, every hypothesis that gets there ends at 14 (FDE 2); a = -4
// never does. So the others' futures lower the best of six by 1 - 2 / 3.5.
TEST(InteractionSignalTest, HedgedHypothesesScoreTheBestOfSix) {
  const TargetSignal s = MeasureTargetSignal(HeldByStoppedLeader(), InteractionSignalOptions{});
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.hedged_free_flow_fde, 3.5, 1e-9);
  EXPECT_NEAR(s.hedged_oracle_fde, 2.0, 1e-9);
  InteractionSignalAccumulator acc(InteractionSignalOptions{});
  acc.Add(HeldByStoppedLeader());
  acc.Add(SceneWithTarget([](double t) { return 10 * t; }));  // cruising: both 0
  const InteractionSignalSummary summary = acc.Summary();
  EXPECT_NEAR(summary.hedged_free_flow_fde, 1.75, 1e-9);
  EXPECT_NEAR(summary.hedged_oracle_fde, 1.0, 1e-9);
  EXPECT_NEAR(summary.hedged_oracle_gain(), 1 - 2.0 / 3.5, 1e-9);
  InteractionSignalOptions no_hedge;
  no_hedge.hedge_accelerations.clear();
  std::string error;
  EXPECT_FALSE(no_hedge.IsValid(&error));
  EXPECT_EQ(error, "hedge_accelerations must be one or more finite values");
}

TEST(InteractionSignalTest, ACrossingAgentHoldsTheOracleWhileInTheBand) {
  io::Scene scene = SceneWithTarget([](double t) { return 10 * t; });
  scene.tracks.push_back(MakeTrack("cross", io::ObjectType::kOthers,
                                   [](double t) { return Eigen::Vector2d(12, -5.25 + 5 * t); }));
  const TargetSignal s = MeasureTargetSignal(scene, InteractionSignalOptions{});
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.free_flow_fde, 0, 1e-9);
  EXPECT_NEAR(s.oracle_fde, 8.0, 1e-6);
  EXPECT_TRUE(s.has_crossing);
  EXPECT_FALSE(s.has_leader);
}

TEST(InteractionSignalTest, OncomingAndSideAgentsDoNotHold) {
  io::Scene scene = SceneWithTarget([](double t) { return 10 * t; });
  scene.tracks.push_back(MakeTrack("oncoming", io::ObjectType::kOthers,
                                   [](double t) { return Eigen::Vector2d(60 - 10 * t, 1.0); }));
  scene.tracks.push_back(MakeTrack("beside", io::ObjectType::kOthers,
                                   [](double t) { return Eigen::Vector2d(15 + 2 * t, 3.5); }));
  const TargetSignal s = MeasureTargetSignal(scene, InteractionSignalOptions{});
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.oracle_fde, 0, 1e-9);
  EXPECT_FALSE(s.has_leader || s.has_crossing);
  EXPECT_TRUE(s.near);  // the oncoming car passes within 1 m of the path
}

TEST(InteractionSignalTest, SummaryAveragesAndSharesOverMeasuredTargets) {
  InteractionSignalAccumulator acc(InteractionSignalOptions{});
  acc.Add(SceneWithTarget([](double t) { return 10 * t; }));
  acc.Add(HeldByStoppedLeader());
  io::Scene unmeasured = SceneWithTarget([](double t) { return 10 * t; });
  for (int s = io::kArgoverse1Horizon.now_step() + 1; s < io::kArgoverse1Horizon.total_steps(); ++s)
    unmeasured.tracks[0].valid[s] = false;
  acc.Add(unmeasured);
  const InteractionSignalSummary sum = acc.Summary();
  EXPECT_EQ(sum.scenes, 3);
  EXPECT_EQ(sum.measured, 2);
  EXPECT_EQ(sum.departs, 1);
  EXPECT_EQ(sum.oracle_applies, 1);
  EXPECT_NEAR(sum.free_flow_fde, 7.0, 1e-9);  // (0 + 14) / 2
  EXPECT_NEAR(sum.oracle_fde, 1.0, 1e-9);     // (0 + 2) / 2
  EXPECT_NEAR(sum.oracle_gain(), 1 - 1.0 / 7.0, 1e-9);
  EXPECT_NEAR(sum.applies_oracle_gain(), 1 - 2.0 / 14.0, 1e-9);
}

// Over files: the same sums as adding the readable scenes one by one; an
// unreadable file (2 timestamps) is counted, its message kept up to the cap.
TEST(InteractionSignalTest, FilesAreMeasuredAndUnreadableOnesCounted) {
  const std::string data = std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/";
  std::vector<std::string> files = {data + "api_fixture_0.csv"};
  InteractionSignalAccumulator expected(InteractionSignalOptions{});
  for (const char* name : {"2645", "3700", "3828", "3861", "4791"}) {
    files.push_back(data + "data/" + name + ".csv");
    io::Scene scene;
    std::string error;
    ASSERT_TRUE(io::ReadArgoverseCsv(files.back(), &scene, &error)) << error;
    expected.Add(scene);
  }
  int skipped = 0;
  std::vector<std::string> messages;
  const InteractionSignalSummary summary =
      MeasureInteractionSignal(files, InteractionSignalOptions{}, &skipped, &messages);
  EXPECT_EQ(summary.ToJson(), expected.Summary().ToJson());
  EXPECT_EQ(skipped, 1);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("api_fixture_0.csv"), std::string::npos) << messages[0];

  messages.clear();
  MeasureInteractionSignal(files, InteractionSignalOptions{}, &skipped, &messages,
                           /*max_messages=*/0);
  EXPECT_EQ(skipped, 1);
  EXPECT_TRUE(messages.empty());
}

}  // namespace
}  // namespace ssli::interact
