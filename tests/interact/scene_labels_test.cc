// SPEC §2-§4 end to end on hand-built scenes (LabelScene). Agents move at
// 1 m per step along straight lines (or the TurnAt29 corner), so every
// closest approach, its steps and every label is worked out in the comments.
// Future step k is absolute step 19 + k.
#include "interact/scene_labels.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/interact/test_scenes.h"

namespace ssli::interact {
namespace {

using testing::AddTrack;
using testing::EmptyScene;
using testing::Line;
using testing::MakeLane;
using testing::MakeTrack;
using testing::PositionAt;
using testing::TurnAt29;

io::Scene TwoAgents(const PositionAt& target, const PositionAt& other) {
  io::Scene scene = EmptyScene();
  AddTrack(&scene, MakeTrack("T", target), io::ObjectType::kAgent);
  AddTrack(&scene, MakeTrack("j", other));
  return scene;
}

SceneLabels Label(const io::Scene& scene, const io::VectorMap* map = nullptr,
                  const LabelOptions& options = LabelOptions()) {
  SceneLabels labels;
  std::string error;
  EXPECT_TRUE(LabelScene(scene, map, options, &labels, &error)) << error;
  return labels;
}

// The only candidate's record.
const CandidateLabel& Only(const SceneLabels& labels) {
  EXPECT_EQ(labels.candidates.size(), 1u);
  return labels.candidates.at(0);
}

// Target along +x at 10 m/s through (0, 0) at step 19: future step k at (k, 0).
const PositionAt kTargetStraight = Line({0, 0}, {10, 0});

TEST(SceneLabelsTest, LeaderFourMetresAheadInTheSameLaneIsCloseLead) {
  // j(k) = (4 + k, 0). ||T(t1) - j(t2)|| = |t1 - t2 - 4| is 0 whenever
  // t1 = t2 + 4; the smallest t1 is 5 (t2 = 1): t1 > t2, j leads.
  const SceneLabels l = Label(TwoAgents(kTargetStraight, Line({4, 0}, {10, 0})));
  const CandidateLabel& c = Only(l);
  EXPECT_EQ(l.intent, Intent::kStraight);
  EXPECT_EQ(c.track_index, 1);
  EXPECT_TRUE(c.d_min_exact);
  EXPECT_EQ(c.d_min, 0.0);
  EXPECT_EQ(c.t1, 5);
  EXPECT_EQ(c.t2, 1);
  EXPECT_FALSE(c.oncoming);
  EXPECT_TRUE(c.kept);
  EXPECT_TRUE(l.interactive);
  EXPECT_EQ(l.num_kept, 1);
  // RG at k = 20: |20 - 24| = 4. CD: D = 4 at every common step -> 0.
  // DM: Dir = 4 - 4 = 0 -> steady. TI: same lane (y = 0, h = 0), d_I = 0.
  ASSERT_TRUE(c.labels[PretextTask::kRangeGap].valid &&
              c.labels[PretextTask::kClosestDistance].valid &&
              c.labels[PretextTask::kDirectionOfMovement].valid &&
              c.labels[PretextTask::kTypeOfInteraction].valid);
  EXPECT_EQ(c.labels[PretextTask::kRangeGap].value, 4.0);
  EXPECT_EQ(c.labels.cd_distance, 4.0);
  EXPECT_EQ(c.labels[PretextTask::kClosestDistance].class_id(), 0);
  EXPECT_EQ(c.labels.dm_change, 0.0);
  EXPECT_EQ(c.labels[PretextTask::kDirectionOfMovement].class_id(), kDmSteady);
  EXPECT_EQ(c.labels[PretextTask::kTypeOfInteraction].As<Interaction>(), Interaction::kCloseLead);
  // Only the target and this candidate were smoothed.
  EXPECT_EQ(l.smoothed_track, (std::vector<int>{0, 1}));
  EXPECT_EQ(c.smoothed, 1);
}

TEST(SceneLabelsTest, FollowerFourMetresBehindIsCloseFollow) {
  // j(k) = (k - 4, 0): zero distance when t2 = t1 + 4, smallest t1 = 1.
  const CandidateLabel c = Only(Label(TwoAgents(kTargetStraight, Line({-4, 0}, {10, 0}))));
  EXPECT_EQ(c.t1, 1);
  EXPECT_EQ(c.t2, 5);
  EXPECT_EQ(c.labels[PretextTask::kTypeOfInteraction].As<Interaction>(), Interaction::kCloseFollow);
}

TEST(SceneLabelsTest, SameLaneByCorridorWithAMap) {
  // One lane along the x axis: both agents match it, j is in T's corridor;
  // the labels equal the map-free ones.
  io::VectorMap map;
  map.AddLane(MakeLane(1, {{-200, 0}, {-20, 0}}));
  map.AddLane(MakeLane(2, {{-20, 0}, {200, 0}}));
  io::Lane a = map.lane(0), b = map.lane(1);
  io::VectorMap linked;
  testing::Link(&a, &b);
  linked.AddLane(a);
  linked.AddLane(b);
  const SceneLabels l = Label(TwoAgents(kTargetStraight, Line({4, 0}, {10, 0})), &linked);
  EXPECT_EQ(l.intent_evidence.lane_now, 1);
  EXPECT_TRUE(l.intent_evidence.lane_change_by_map);
  EXPECT_EQ(l.intent, Intent::kStraight);
  EXPECT_EQ(Only(l).labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kCloseLead);
}

TEST(SceneLabelsTest, OncomingCarThreeMetresAwayIsDroppedWhenGoingStraight) {
  // j(k) = (20 - k, 3), heading 180 deg. ||T(t1) - j(t2)||^2 =
  // (t1 + t2 - 20)^2 + 9: d = 3 at t1 + t2 = 20, smallest t1 = 1 (t2 = 19).
  // Closing: sqrt(20^2 + 9) at step 19 > 3 at step 29.
  const SceneLabels l = Label(TwoAgents(kTargetStraight, Line({20, 3}, {-10, 0})));
  const CandidateLabel& c = Only(l);
  EXPECT_EQ(c.d_min, 3.0);
  EXPECT_EQ(c.t1, 1);
  EXPECT_EQ(c.t2, 19);
  EXPECT_TRUE(c.oncoming);
  EXPECT_FALSE(c.kept);
  EXPECT_EQ(c.smoothed, 1);  // the heading test needed j's smoothing
  EXPECT_FALSE(l.interactive);
  EXPECT_EQ(l.num_dropped_oncoming, 1);
  // RG exists for every candidate: T(20) = (20, 0), j(20) = (0, 3).
  EXPECT_TRUE(c.labels[PretextTask::kRangeGap].valid);
  EXPECT_DOUBLE_EQ(c.labels[PretextTask::kRangeGap].value, std::sqrt(409.0));
  EXPECT_FALSE(c.labels[PretextTask::kClosestDistance].valid);
  EXPECT_FALSE(c.labels[PretextTask::kDirectionOfMovement].valid);
  EXPECT_FALSE(c.labels[PretextTask::kTypeOfInteraction].valid);
}

TEST(SceneLabelsTest, OncomingCarIsKeptWhenTheTargetTurnsLeft) {
  // T: (k, 0) up to k = 10, then (10, k - 10). j(k) = (20 - k, 3).
  // d = 0: T(13) = (10, 3) = j(10), the only zero (T is on y = 3 only at
  // k = 13): t1 = 13 > t2 = 10, j passes first: left-turn-lead.
  const SceneLabels l = Label(TwoAgents(TurnAt29(true), Line({20, 3}, {-10, 0})));
  const CandidateLabel& c = Only(l);
  EXPECT_EQ(l.intent, Intent::kLeftTurn);
  EXPECT_EQ(c.d_min, 0.0);
  EXPECT_EQ(c.t1, 13);
  EXPECT_EQ(c.t2, 10);
  EXPECT_TRUE(c.oncoming);
  EXPECT_TRUE(c.kept);
  EXPECT_TRUE(l.interactive);
  EXPECT_EQ(l.num_dropped_oncoming, 0);
  // RG at k = 20: T (10, 10), j (0, 3): sqrt(149). CD: for k >= 11 the
  // offset is (k - 10, k - 13), smallest at k = 11, 12: sqrt(5) -> 0.
  // DM: D(1) = sqrt(18^2 + 9), D(30) = sqrt(20^2 + 17^2) -> +8.0: receding.
  EXPECT_DOUBLE_EQ(c.labels[PretextTask::kRangeGap].value, std::sqrt(149.0));
  EXPECT_DOUBLE_EQ(c.labels.cd_distance, std::sqrt(5.0));
  EXPECT_EQ(c.labels[PretextTask::kClosestDistance].class_id(), 0);
  EXPECT_DOUBLE_EQ(c.labels.dm_change, std::sqrt(689.0) - std::sqrt(333.0));
  EXPECT_EQ(c.labels[PretextTask::kDirectionOfMovement].class_id(), kDmReceding);
  EXPECT_EQ(c.labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kLeftTurnLead);
}

TEST(SceneLabelsTest, OncomingCarIsDroppedWhenTheTargetTurnsRight) {
  // T turns to -y at (10, 0); closest is still 3 m, at y = 0 vs y = 3.
  const SceneLabels l = Label(TwoAgents(TurnAt29(false), Line({20, 3}, {-10, 0})));
  EXPECT_EQ(l.intent, Intent::kRightTurn);
  EXPECT_EQ(Only(l).d_min, 3.0);
  EXPECT_TRUE(Only(l).oncoming);
  EXPECT_FALSE(Only(l).kept);
}

TEST(SceneLabelsTest, CarInTheRightNeighbourLaneOfALeftTurnIsWeak) {
  // j(k) = (k, -2.5): frame y = -2.5 with h = 0: the right neighbour lane.
  // d_I = 2.5 (T(1) vs j(1)) <= eps_d, so only the lane rule makes it weak.
  const SceneLabels left = Label(TwoAgents(TurnAt29(true), Line({0, -2.5}, {10, 0})));
  EXPECT_EQ(left.intent, Intent::kLeftTurn);
  EXPECT_EQ(Only(left).d_min, 2.5);
  EXPECT_TRUE(Only(left).kept);
  EXPECT_EQ(Only(left).labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kWeak);
  // Turning right instead, T crosses y = -2.5 between T(12) = (10, -2) and
  // T(13) = (10, -3), both 0.5 from j(10) = (10, -2.5): smallest t1 = 12 >
  // t2 = 10. The right neighbour does not make a right turn weak.
  const SceneLabels right = Label(TwoAgents(TurnAt29(false), Line({0, -2.5}, {10, 0})));
  EXPECT_EQ(right.intent, Intent::kRightTurn);
  EXPECT_EQ(Only(right).d_min, 0.5);
  EXPECT_EQ(Only(right).t1, 12);
  EXPECT_EQ(Only(right).t2, 10);
  EXPECT_EQ(Only(right).labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kCloseLead);
}

TEST(SceneLabelsTest, RightNeighbourLaneByMapCorridors) {
  // Lanes: A (y = 0, up to the junction at x = 10), a LEFT lane up +y from
  // there, and N (y = -3.5) = A's right neighbour. j at y = -2.9 is 2.9 m
  // from A but 0.6 m from N: it matches N. d_I = 2.9 <= 3.
  io::VectorMap map;
  io::Lane a = MakeLane(100, {{-200, 0}, {10, 0}});
  io::Lane turn = MakeLane(101, {{10, 0}, {10, 100}}, io::TurnDirection::kLeft);
  io::Lane n = MakeLane(200, {{-200, -3.5}, {200, -3.5}});
  testing::Link(&a, &turn);
  a.r_neighbor_id = 200;
  map.AddLane(a);
  map.AddLane(turn);
  map.AddLane(n);
  const SceneLabels l = Label(TwoAgents(TurnAt29(true), Line({0, -2.9}, {10, 0})), &map);
  EXPECT_EQ(l.intent, Intent::kLeftTurn);
  EXPECT_GE(l.intent_evidence.left_lane_steps, 10);
  EXPECT_EQ(l.intent_evidence.lane_now, 0);
  EXPECT_DOUBLE_EQ(Only(l).d_min, 2.9);
  EXPECT_EQ(Only(l).labels[PretextTask::kTypeOfInteraction].As<Interaction>(), Interaction::kWeak);
  // Without the neighbour link j is in no relation to T's lane: not weak.
  io::VectorMap unlinked;
  a.r_neighbor_id.reset();
  unlinked.AddLane(a);
  unlinked.AddLane(turn);
  unlinked.AddLane(n);
  const SceneLabels u = Label(TwoAgents(TurnAt29(true), Line({0, -2.9}, {10, 0})), &unlinked);
  EXPECT_NE(Only(u).labels[PretextTask::kTypeOfInteraction].As<Interaction>(), Interaction::kWeak);
}

TEST(SceneLabelsTest, EqualStepTiesUseTheFrameX) {
  // j1(k) = (k + 0.5, 1): |t1 - t2 - 0.5|^2 + 1 is smallest (1.25) for
  // t1 - t2 in {0, 1}; the smallest t1 is 1, with t2 = 1. At that step
  // p_j - p_T = (0.5, 1): ahead, lead. j2(k) = (k - 0.5, 1): t1 - t2 in
  // {0, -1}, t1 = 1, smallest t2 = 1; p_j - p_T = (-0.5, 1): follow.
  io::Scene scene = EmptyScene();
  AddTrack(&scene, MakeTrack("T", kTargetStraight), io::ObjectType::kAgent);
  AddTrack(&scene, MakeTrack("ahead", Line({0.5, 1}, {10, 0})));
  AddTrack(&scene, MakeTrack("behind", Line({-0.5, 1}, {10, 0})));
  const SceneLabels l = Label(scene);
  ASSERT_EQ(l.candidates.size(), 2u);
  for (const CandidateLabel& c : l.candidates) {
    EXPECT_DOUBLE_EQ(c.d_min, std::sqrt(1.25));
    EXPECT_EQ(c.t1, 1);
    EXPECT_EQ(c.t2, 1);
  }
  EXPECT_EQ(l.candidates[0].labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kCloseLead);
  EXPECT_EQ(l.candidates[1].labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kCloseFollow);
  EXPECT_EQ(l.num_kept, 2);
}

TEST(SceneLabelsTest, CandidateRules) {
  // All 4 m ahead in T's lane, differing only in which steps exist.
  io::Scene scene = EmptyScene();
  AddTrack(&scene, MakeTrack("T", kTargetStraight), io::ObjectType::kAgent);
  const PositionAt ahead = Line({4, 0}, {10, 0});
  AddTrack(&scene, MakeTrack("nine", ahead, 0, 28));    // future steps 20..28: 9
  AddTrack(&scene, MakeTrack("ten", ahead, 0, 29));     // 20..29: 10
  io::Track gappy = MakeTrack("gappy", ahead, 10, 49);  // 10 of 30 future steps
  for (int s = 20; s < 50; ++s) gappy.valid[s] = (s % 3 == 0);
  AddTrack(&scene, gappy);
  io::Track no_now = MakeTrack("no_now", ahead);  // not observed at step 19
  no_now.valid[19] = false;
  AddTrack(&scene, no_now);
  AddTrack(&scene, MakeTrack("box_edge", Line({100, -100}, {10, 0})));  // on the box: kept
  AddTrack(&scene, MakeTrack("outside", Line({100.001, 0}, {10, 0})));
  AddTrack(&scene, MakeTrack("late", ahead, 19, 49));  // appears at step 19
  const SceneLabels l = Label(scene);
  std::vector<std::string> ids;
  for (const CandidateLabel& c : l.candidates) ids.push_back(scene.tracks[c.track_index].id);
  EXPECT_EQ(ids, (std::vector<std::string>{"ten", "gappy", "box_edge", "late"}));
  EXPECT_EQ(l.num_kept, 3);  // box_edge never comes within 5 m
}

TEST(SceneLabelsTest, TargetWithFewFutureStepsAndNoFuture) {
  // T observed to step 24 (5 future steps): d_Tj over those only.
  io::Scene scene = EmptyScene();
  AddTrack(&scene, MakeTrack("T", kTargetStraight, 0, 24), io::ObjectType::kAgent);
  AddTrack(&scene, MakeTrack("j", Line({30, 1}, {-1, 0})));  // j(k) = (30 - 0.1 k, 1)
  SceneLabels l = Label(scene);
  // Nearest pair: T(5) = (5, 0) and j(30) = (27, 1): sqrt(22^2 + 1).
  EXPECT_DOUBLE_EQ(Only(l).d_min, std::sqrt(485.0));
  EXPECT_FALSE(Only(l).labels[PretextTask::kRangeGap].valid);  // T has no step 39
  // T ending at step 19: no future pair at all, no interaction.
  io::Scene none = EmptyScene();
  AddTrack(&none, MakeTrack("T", kTargetStraight, 0, 19), io::ObjectType::kAgent);
  AddTrack(&none, MakeTrack("j", Line({4, 0}, {10, 0})));
  l = Label(none);
  EXPECT_TRUE(std::isinf(Only(l).d_min));
  EXPECT_FALSE(l.interactive);
}

TEST(SceneLabelsTest, StationaryTarget) {
  // T parked at the origin: static (no heading), moved 0: Other. j(k) =
  // (-10 + 0.5 k, 2) passes at 2 m: all T points are equal, so t1 = 1 and
  // t2 = 20 (j at (0, 2)): t1 < t2, close-follow. A static target is never
  // in an oncoming pair, so j2 coming head-on, j2(k) = (20 - k, 1), is kept.
  io::Scene scene = EmptyScene();
  AddTrack(&scene, MakeTrack("T", [](int) { return Eigen::Vector2d(0, 0); }),
           io::ObjectType::kAgent);
  AddTrack(&scene, MakeTrack("j", Line({-10, 2}, {5, 0})));
  AddTrack(&scene, MakeTrack("j2", Line({20, 1}, {-10, 0})));
  const SceneLabels l = Label(scene);
  EXPECT_TRUE(l.smoothed[0].is_static);
  EXPECT_EQ(l.frame.heading, 0.0);  // raw p19 - p18 = 0: city +x
  EXPECT_EQ(l.intent, Intent::kOther);
  ASSERT_EQ(l.candidates.size(), 2u);
  const CandidateLabel& j = l.candidates[0];
  EXPECT_EQ(j.d_min, 2.0);
  EXPECT_EQ(j.t1, 1);
  EXPECT_EQ(j.t2, 20);
  EXPECT_TRUE(j.kept);
  EXPECT_EQ(j.labels[PretextTask::kTypeOfInteraction].As<Interaction>(), Interaction::kCloseFollow);
  EXPECT_EQ(j.labels[PretextTask::kRangeGap].value, 2.0);
  // DM: D(1) = |(-9.5, 2)|, D(30) = |(5, 2)|: -4.32 -> closing.
  EXPECT_DOUBLE_EQ(j.labels.dm_change, std::sqrt(29.0) - std::sqrt(94.25));
  EXPECT_EQ(j.labels[PretextTask::kDirectionOfMovement].class_id(), kDmClosing);
  const CandidateLabel& j2 = l.candidates[1];
  EXPECT_EQ(j2.d_min, 1.0);
  EXPECT_FALSE(j2.oncoming);
  EXPECT_TRUE(j2.kept);
  EXPECT_EQ(j2.t2, 20);
  // No rule needed a candidate's heading (static target; intent Other has no
  // lane rule): only the target was smoothed.
  EXPECT_EQ(l.smoothed.size(), 1u);
  EXPECT_EQ(j.smoothed, -1);
  EXPECT_EQ(j2.smoothed, -1);
}

TEST(SceneLabelsTest, CandidatesAreSmoothedOnlyWhenARuleNeedsThem) {
  // Straight target. "oncoming" closes in head-on (heading needed);
  // "beside" drives parallel 4.5 m to the right: not closing, and d_I = 4.5
  // > eps_d makes it weak whatever its lane (no heading needed); "far" is
  // not interacting at all; "gap" is 4 m ahead with step 29 missing, so the
  // closing test needs its smoothed position there.
  io::Scene scene = EmptyScene();
  AddTrack(&scene, MakeTrack("T", kTargetStraight), io::ObjectType::kAgent);
  AddTrack(&scene, MakeTrack("oncoming", Line({20, 3}, {-10, 0})));
  AddTrack(&scene, MakeTrack("beside", Line({0, -4.5}, {10, 0})));
  AddTrack(&scene, MakeTrack("far", Line({0, 50}, {10, 0})));
  io::Track gap = MakeTrack("gap", Line({4, 0}, {10, 0}));
  gap.valid[29] = false;
  AddTrack(&scene, gap);
  const SceneLabels l = Label(scene);
  ASSERT_EQ(l.candidates.size(), 4u);
  EXPECT_GE(l.candidates[0].smoothed, 1);
  EXPECT_TRUE(l.candidates[0].oncoming);
  EXPECT_EQ(l.candidates[1].smoothed, -1);
  EXPECT_TRUE(l.candidates[1].kept);
  EXPECT_EQ(l.candidates[1].labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kWeak);
  EXPECT_EQ(l.candidates[2].smoothed, -1);
  EXPECT_GE(l.candidates[3].smoothed, 1);
  EXPECT_EQ(l.candidates[3].labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kCloseLead);
  EXPECT_EQ(l.smoothed_track, (std::vector<int>{0, 1, 4}));
}

TEST(SceneLabelsTest, NoCandidatesIsNonInteractive) {
  io::Scene scene = EmptyScene();
  AddTrack(&scene, MakeTrack("T", kTargetStraight), io::ObjectType::kAgent);
  AddTrack(&scene, MakeTrack("far", Line({0, 150}, {10, 0})));  // outside the box
  const SceneLabels l = Label(scene);
  EXPECT_TRUE(l.candidates.empty());
  EXPECT_FALSE(l.interactive);
  EXPECT_EQ(l.smoothed.size(), 1u);
}

TEST(SceneLabelsTest, MapWithoutNearbyLanesGivesTheMapFreeLabels) {
  io::VectorMap far;
  far.AddLane(MakeLane(1, {{-300, 500}, {300, 500}}));
  const io::Scene scene = TwoAgents(TurnAt29(true), Line({0, -2.5}, {10, 0}));
  const SceneLabels with_map = Label(scene, &far);
  const SceneLabels map_free = Label(scene);
  EXPECT_EQ(with_map.intent, map_free.intent);
  EXPECT_EQ(Only(with_map).labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kWeak);
  EXPECT_EQ(Only(map_free).labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
            Interaction::kWeak);
}

TEST(SceneLabelsTest, ErrorsNameTheScene) {
  io::Scene scene = TwoAgents(kTargetStraight, Line({4, 0}, {10, 0}));
  scene.name = "s1";
  scene.tracks[0].valid[19] = false;
  SceneLabels labels;
  std::string error;
  EXPECT_FALSE(LabelScene(scene, nullptr, LabelOptions(), &labels, &error));
  EXPECT_EQ(error, "s1: AGENT not observed at step 19");
  LabelOptions bad;
  bad.interaction_distance = -1;
  scene.tracks[0].valid[19] = true;
  EXPECT_FALSE(LabelScene(scene, nullptr, bad, &labels, &error));
  EXPECT_EQ(error, "s1: LabelOptions: interaction_distance must be > 0");
}

// Random busy scenes: the broad-phase path (lower bounds for far
// candidates) gives the same labels as exact distances for everybody, and
// every lower bound is below the exact value and >= d_th.
TEST(SceneLabelsTest, BroadPhaseChangesNoLabel) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  int kept = 0, far = 0;
  for (int trial = 0; trial < 20; ++trial) {
    io::Scene scene = EmptyScene();
    AddTrack(&scene, MakeTrack("T", Line({0, 0}, {8 * normal(rng), 8 * normal(rng)})),
             io::ObjectType::kAgent);
    for (int i = 0; i < 60; ++i) {
      const Eigen::Vector2d p(25 * normal(rng), 25 * normal(rng));
      const Eigen::Vector2d v(8 * normal(rng), 8 * normal(rng));
      std::string id = "a";
      id += std::to_string(i);
      AddTrack(&scene, MakeTrack(id, Line(p, v)));
    }
    LabelOptions exact;
    exact.exact_far_distances = true;
    const SceneLabels fast = Label(scene);
    const SceneLabels full = Label(scene, nullptr, exact);
    ASSERT_EQ(fast.candidates.size(), full.candidates.size());
    EXPECT_EQ(fast.num_kept, full.num_kept);
    for (size_t k = 0; k < fast.candidates.size(); ++k) {
      const CandidateLabel& a = fast.candidates[k];
      const CandidateLabel& b = full.candidates[k];
      ASSERT_TRUE(b.d_min_exact);
      if (a.d_min_exact) {
        EXPECT_EQ(a.d_min, b.d_min);
      } else {
        ++far;
        EXPECT_LE(a.d_min, b.d_min * (1 + 1e-12));  // equal up to rounding at box corners
        EXPECT_GE(a.d_min, 5.0);
        EXPECT_GE(b.d_min, 5.0);
      }
      EXPECT_EQ(a.kept, b.kept);
      EXPECT_EQ(a.oncoming, b.oncoming);
      EXPECT_EQ(a.labels[PretextTask::kTypeOfInteraction].valid,
                b.labels[PretextTask::kTypeOfInteraction].valid);
      EXPECT_EQ(a.labels[PretextTask::kTypeOfInteraction].As<Interaction>(),
                b.labels[PretextTask::kTypeOfInteraction].As<Interaction>());
      EXPECT_EQ(a.labels[PretextTask::kRangeGap].value, b.labels[PretextTask::kRangeGap].value);
      kept += a.kept;
    }
  }
  EXPECT_GT(kept, 10);
  EXPECT_GT(far, 200);
}

}  // namespace
}  // namespace ssli::interact
