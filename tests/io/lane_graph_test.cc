// SPEC §1 lane graph: nodes, dilated pre/suc at exact hop counts, left/right.
#include "io/lane_graph.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace ssli::io {
namespace {

std::set<std::pair<int, int>> AsSet(const EdgeList& e) {
  std::set<std::pair<int, int>> s;
  for (int i = 0; i < e.size(); ++i) s.insert({e.u[i], e.v[i]});
  return s;
}

TEST(DilateEdgesTest, ChainHasExactHopCounts) {
  // 0 -> 1 -> ... -> 39 as "suc": u's successor is v = u + 1.
  EdgeList chain;
  for (int u = 0; u + 1 < 40; ++u) chain.u.push_back(u), chain.v.push_back(u + 1);
  const auto dilated = DilateEdges(chain, 40);
  for (int i = 0; i < kNumDilations; ++i) {
    const int hops = kDilationHops[i];
    ASSERT_EQ(dilated[i].size(), 40 - hops) << hops;
    for (int e = 0; e < dilated[i].size(); ++e) EXPECT_EQ(dilated[i].v[e], dilated[i].u[e] + hops);
  }
}

TEST(DilateEdgesTest, BranchesAreWalksWithoutDuplicates) {
  // Diamond 0 -> {1, 2} -> 3 -> 4: two walks of 2 hops from 0 to 3 count once.
  EdgeList e;
  for (auto [u, v] : {std::pair{0, 1}, {0, 2}, {1, 3}, {2, 3}, {3, 4}})
    e.u.push_back(u), e.v.push_back(v);
  const auto d = DilateEdges(e, 5);
  EXPECT_EQ(AsSet(d[1]), (std::set<std::pair<int, int>>{{0, 3}, {1, 4}, {2, 4}}));
  EXPECT_EQ(AsSet(d[2]), (std::set<std::pair<int, int>>{}));  // longest walk is 3 hops
}

VectorMap TwoLaneRoad() {
  // Lane 10: (0,0)->(10,0)->(20,0); its successor 11: (20,0)->(30,0)->(40,0).
  // Lane 20 runs parallel 3.5 m to the left of 10 (same direction).
  // Lane 30 is 3.5 m to the right of 10 but runs the other way.
  VectorMap map;
  Lane a;
  a.id = 10;
  a.centerline = {{0, 0}, {10, 0}, {20, 0}};
  a.successors = {11};
  a.l_neighbor_id = 20;
  a.r_neighbor_id = 30;
  a.has_traffic_control = true;
  Lane b;
  b.id = 11;
  b.centerline = {{20, 0}, {30, 0}, {40, 0}};
  b.predecessors = {10};
  b.turn_direction = TurnDirection::kLeft;
  b.is_intersection = true;
  Lane c;
  c.id = 20;
  c.centerline = {{0, 3.5}, {10, 3.5}, {20, 3.5}};
  c.r_neighbor_id = 10;
  Lane d;
  d.id = 30;
  d.centerline = {{20, -3.5}, {10, -3.5}, {0, -3.5}};
  map.AddLane(a);
  map.AddLane(b);
  map.AddLane(c);
  map.AddLane(d);
  return map;
}

TEST(LaneGraphTest, NodesFlagsAndEdgesOfHandBuiltRoad) {
  const VectorMap map = TwoLaneRoad();
  LaneGraph g;
  BuildLaneGraph(map, TargetFrame::FromOriginAndHeading({0, 0}, 0.0), {}, &g);
  ASSERT_EQ(g.num_nodes(), 8);  // 2 segments per lane
  // Node order follows lane order: 10 -> nodes 0,1; 11 -> 2,3; 20 -> 4,5; 30 -> 6,7.
  EXPECT_FLOAT_EQ(g.ctrs(0, 0), 5);
  EXPECT_FLOAT_EQ(g.ctrs(3, 0), 35);
  EXPECT_FLOAT_EQ(g.feats(6, 0), -10);
  EXPECT_EQ(g.lane_id[2], 11);
  EXPECT_FLOAT_EQ(g.turn(2, 0), 1);
  EXPECT_FLOAT_EQ(g.turn(2, 1), 0);
  EXPECT_FLOAT_EQ(g.intersect(3, 0), 1);
  EXPECT_FLOAT_EQ(g.control(0, 0), 1);
  EXPECT_FLOAT_EQ(g.control(2, 0), 0);
  // Successors: 0 -> 1 -> 2 -> 3 inside and across lanes, 4 -> 5, 6 -> 7.
  EXPECT_EQ(AsSet(g.suc[0]),
            (std::set<std::pair<int, int>>{{0, 1}, {1, 2}, {2, 3}, {4, 5}, {6, 7}}));
  EXPECT_EQ(AsSet(g.pre[0]),
            (std::set<std::pair<int, int>>{{1, 0}, {2, 1}, {3, 2}, {5, 4}, {7, 6}}));
  EXPECT_EQ(AsSet(g.suc[1]), (std::set<std::pair<int, int>>{{0, 2}, {1, 3}}));
  EXPECT_EQ(g.suc[2].size(), 0);
  // Left of lane 10: the parallel lane 20, node by node (3.5 m < 6 m, 0 deg).
  EXPECT_EQ(AsSet(g.left), (std::set<std::pair<int, int>>{{0, 4}, {1, 5}}));
  // Right of 10 is lane 30, but it runs the opposite way (180 deg): no edge.
  // Lane 20's right neighbour is 10 or its successor 11: nearest nodes 0, 1.
  EXPECT_EQ(AsSet(g.right), (std::set<std::pair<int, int>>{{4, 0}, {5, 1}}));
}

TEST(LaneGraphTest, FrameTransformAndBoxSelection) {
  const VectorMap map = TwoLaneRoad();
  // Frame at (30, 0) heading +90 deg: city +y is frame +x.
  LaneGraph g;
  LaneGraphOptions options;
  options.box = 12;  // frame |x|,|y| <= 12 keeps lanes whose box meets it
  BuildLaneGraph(map, TargetFrame::FromOriginAndHeading({30, 0}, M_PI / 2), options, &g);
  // Lane 10 spans city x 0..20 -> frame y 30..10: meets. Lane 11 (x 20..40) meets.
  // Lane 20 (x 0..20, y 3.5) -> frame (3.5, 30..10): meets. Lane 30 meets too.
  ASSERT_EQ(g.num_nodes(), 8);
  // City (25, 0) (lane 11's first midpoint) -> frame (0, 5).
  EXPECT_NEAR(g.ctrs(2, 0), 0.0, 1e-5);
  EXPECT_NEAR(g.ctrs(2, 1), 5.0, 1e-5);
  options.box = 5;  // now lane 10 (frame y >= 10) is out
  BuildLaneGraph(map, TargetFrame::FromOriginAndHeading({30, 0}, M_PI / 2), options, &g);
  EXPECT_EQ(g.num_nodes(), 2);
  EXPECT_EQ(g.lane_id[0], 11);
  // Only the edge inside lane 11: its predecessor lane is outside the graph.
  EXPECT_EQ(AsSet(g.pre[0]), (std::set<std::pair<int, int>>{{1, 0}}));
}

TEST(LaneGraphTest, EmptyMapGivesEmptyWellShapedGraph) {
  LaneGraph g;
  BuildLaneGraph(VectorMap(), TargetFrame(), {}, &g);
  EXPECT_EQ(g.num_nodes(), 0);
  EXPECT_EQ(g.ctrs.cols(), 2);
  EXPECT_EQ(g.control.cols(), 1);
  for (int d = 0; d < kNumDilations; ++d) EXPECT_EQ(g.pre[d].size(), 0);
}

}  // namespace
}  // namespace ssli::io
