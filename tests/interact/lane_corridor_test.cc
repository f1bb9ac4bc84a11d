#include "interact/lane_corridor.h"

#include <numbers>

#include <gtest/gtest.h>

#include "interact/lane_matching.h"
#include "tests/interact/test_scenes.h"

namespace ssli::interact {
namespace {

using testing::Link;
using testing::MakeLane;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(AngleDifferenceTest, WrapsIntoZeroToPi) {
  EXPECT_DOUBLE_EQ(AngleDifference(0.0, std::numbers::pi / 2), std::numbers::pi / 2);
  EXPECT_NEAR(AngleDifference(3.1, -3.1), 2 * std::numbers::pi - 6.2, 1e-12);
  EXPECT_NEAR(AngleDifference(10 * std::numbers::pi + 0.1, 0.0), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(AngleDifference(0.0, std::numbers::pi), std::numbers::pi);
}

class LaneMatchingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    map_.AddLane(MakeLane(10, {{0, 0}, {50, 0}}));   // index 0, east
    map_.AddLane(MakeLane(7, {{0, 2}, {50, 2}}));    // index 1, east
    map_.AddLane(MakeLane(3, {{50, -1}, {0, -1}}));  // index 2, west
  }
  int Match(Eigen::Vector2d p, std::optional<double> heading_deg) {
    std::optional<double> h;
    if (heading_deg) h = *heading_deg * kDeg;
    return MatchLane(map_, p, h, 3.0, 45.0);
  }
  io::VectorMap map_;
};

TEST_F(LaneMatchingTest, NearestAlignedSegmentWithTiesToTheLowestId) {
  EXPECT_EQ(Match({10, 1}, 0.0), 1);     // lanes 10 and 7 both 1 m away: id 7
  EXPECT_EQ(Match({10, 0.5}, 0.0), 0);   // lane 10 nearer
  EXPECT_EQ(Match({10, -0.9}, 0.0), 0);  // lane 3 is nearer but opposite
  EXPECT_EQ(Match({10, -0.9}, 180.0), 2);
}

TEST_F(LaneMatchingTest, DistanceIsInclusiveAndMeasuredToTheSegment) {
  EXPECT_EQ(Match({10, 5}, 0.0), 1);  // exactly 3 m from lane 7
  EXPECT_EQ(Match({10, 5.01}, 0.0), -1);
  EXPECT_EQ(Match({53, 0}, 0.0), 0);  // 3 m past lane 10's end point
  EXPECT_EQ(Match({53.01, 0}, 0.0), -1);
}

TEST_F(LaneMatchingTest, DirectionTestIsStrictAndSkippedWhenStatic) {
  EXPECT_EQ(Match({10, 0.5}, 44.9), 0);
  EXPECT_EQ(Match({10, 0.5}, -44.9), 0);
  EXPECT_EQ(Match({10, 0.5}, 45.1), -1);
  EXPECT_EQ(Match({10, -0.9}, std::nullopt), 2);  // static: nearest of any direction
  EXPECT_EQ(Match({10, 0.5}, 360.0 + 10.0), 0);   // angles wrap
}

// A chain along +x: P3 P2 P1 | L1 | L2 L3 L4 L5, lengths 30 except L1 (20),
// plus a LEFT turn T1 -> T2 (LEFT) -> T3 (NONE) branching after L2 and a
// RIGHT lane R after T1; N2 (right of L2) -> N3, and M2 right of N2.
class LaneCorridorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto straight = [](int64_t id, double x0, double x1, double y = 0.0) {
      return MakeLane(id, {{x0, y}, {x1, y}});
    };
    // clang-format off
    lanes_ = {straight(1, 0, 20),      straight(2, 20, 50),     straight(3, 50, 80),
              straight(4, 80, 110),    straight(5, 110, 140),   straight(11, -30, 0),
              straight(12, -60, -30),  straight(13, -90, -60),  straight(14, -120, -90),
              MakeLane(21, {{50, 0}, {60, 10}}, io::TurnDirection::kLeft),
              MakeLane(22, {{60, 10}, {60, 40}}, io::TurnDirection::kLeft),
              MakeLane(23, {{60, 40}, {60, 70}}),
              MakeLane(24, {{60, 10}, {70, 10}}, io::TurnDirection::kRight),
              straight(32, 20, 50, -3.5),  straight(33, 50, 80, -3.5),
              straight(42, 20, 50, -7.0)};
    Link(&L(1), &L(2)); Link(&L(2), &L(3)); Link(&L(3), &L(4)); Link(&L(4), &L(5));
    Link(&L(11), &L(1)); Link(&L(12), &L(11)); Link(&L(13), &L(12)); Link(&L(14), &L(13));
    Link(&L(2), &L(21)); Link(&L(21), &L(22)); Link(&L(22), &L(23)); Link(&L(21), &L(24));
    Link(&L(32), &L(33));
    L(2).r_neighbor_id = 32;
    L(32).l_neighbor_id = 2;
    L(32).r_neighbor_id = 42;
    L(33).l_neighbor_id = 3;
    L(3).r_neighbor_id = 33;
    // clang-format on
    for (const io::Lane& lane : lanes_) map_.AddLane(lane);
  }
  io::Lane& L(int64_t id) {
    for (io::Lane& lane : lanes_)
      if (lane.id == id) return lane;
    ADD_FAILURE() << "no lane " << id;
    return lanes_[0];
  }
  std::vector<int> Indices(std::vector<int64_t> ids) {
    std::vector<int> out;
    for (int64_t id : ids) out.push_back(map_.IndexOf(id));
    std::sort(out.begin(), out.end());
    return out;
  }
  int I(int64_t id) { return map_.IndexOf(id); }
  std::vector<io::Lane> lanes_;
  io::VectorMap map_;
};

TEST_F(LaneCorridorTest, AheadAndBehindWithin60MetresInclusive) {
  LaneCorridors c(map_, 60.0);
  // Ahead: L2 begins 0 m after L1's end, L3 30 m, L4 60 m (in), L5 90 m.
  // Behind: P1 ends 0 m before L1's start, P2 30, P3 60 (in), P4 90.
  // T1 (LEFT) is not entered from the NONE lane L2.
  EXPECT_EQ(c.Corridor(I(1)), Indices({1, 2, 3, 4, 11, 12, 13}));
  LaneCorridors shorter(map_, 59.999);
  EXPECT_EQ(shorter.Corridor(I(1)), Indices({1, 2, 3, 11, 12}));
  LaneCorridors zero(map_, 0.0);
  EXPECT_EQ(zero.Corridor(I(1)), Indices({1, 2, 11}));
}

TEST_F(LaneCorridorTest, TurnLanesContinueOnlyIntoTheSameTurnOrNone) {
  LaneCorridors c(map_, 60.0);
  // From T1 (LEFT): ahead T2 (LEFT, gap 0), T3 (NONE, gap 30), not R (RIGHT);
  // behind L2 (gap 0), L1 (gap 30), P1 (gap 50), not P2 (gap 80).
  EXPECT_EQ(c.Corridor(I(21)), Indices({21, 22, 23, 2, 1, 11}));
  // From T3 (NONE) behind: T2 is a LEFT lane entered from a NONE lane: no.
  EXPECT_EQ(c.Corridor(I(23)), Indices({23}));
  EXPECT_TRUE(c.InCorridor(I(21), I(1)));
  EXPECT_FALSE(c.InCorridor(I(1), I(21)));
}

TEST_F(LaneCorridorTest, LaneLengthsAlongCenterlines) {
  LaneCorridors c(map_, 60.0);
  EXPECT_DOUBLE_EQ(c.LaneLength(I(1)), 20.0);
  EXPECT_DOUBLE_EQ(c.LaneLength(I(21)), std::sqrt(200.0));
}

TEST_F(LaneCorridorTest, NeighbourCorridorsAndReach) {
  LaneCorridors c(map_, 60.0);
  // L1's corridor holds L2 (right neighbour N2) and L3 (right neighbour N3).
  EXPECT_EQ(c.RightNeighbourCorridors(I(1)), Indices({32, 33}));
  EXPECT_TRUE(c.LeftNeighbourCorridors(I(1)).empty());
  // One or more right links: N2, N3 and, from N2, M2.
  EXPECT_EQ(c.RightReach(I(1)), Indices({32, 33, 42}));
  EXPECT_TRUE(c.LeftReach(I(1)).empty());
  // From N2: left is L2 (whose corridor is L1..L4 and P1..P3 minus the far ones).
  EXPECT_EQ(c.LeftNeighbourCorridors(I(32)), c.Corridor(I(2)));
  EXPECT_EQ(c.LeftReach(I(32)), c.Corridor(I(2)));
}

TEST(LaneCorridorLoopTest, NeighbourCyclesTerminate) {
  io::VectorMap map;
  io::Lane a = MakeLane(1, {{0, 0}, {10, 0}});
  io::Lane b = MakeLane(2, {{0, 3}, {10, 3}});
  a.l_neighbor_id = 2;
  b.l_neighbor_id = 1;  // malformed: each is the other's left neighbour
  Link(&a, &b);
  Link(&b, &a);  // and a successor loop
  map.AddLane(a);
  map.AddLane(b);
  LaneCorridors c(map, 60.0);
  EXPECT_EQ(c.Corridor(0), (std::vector<int>{0, 1}));
  EXPECT_EQ(c.LeftReach(0), (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace ssli::interact
