// PlanMapRows (the lane nodes each MapNet block must compute for the rows M2A
// reads): the nested sets, the numbering and the renumbered edges of a
// hand-made graph.
#include "nets/map_rows.h"

#include <gtest/gtest.h>

#include "nets/map_net.h"

namespace ssli::nets {
namespace {

// Edges (u, v) of relation `r` of block plan `g`, grouped by target u.
std::vector<std::pair<int, int>> EdgesOf(const GraphRelations& g, int r) {
  std::vector<std::pair<int, int>> edges;
  const RelationIndex& ri = g.relations[r];
  for (int u = 0; u < g.num_targets; ++u) {
    for (int e = ri.target_offsets[u]; e < ri.target_offsets[u + 1]; ++e) {
      edges.emplace_back(u, ri.sources[e]);
    }
  }
  return edges;
}

using Edges = std::vector<std::pair<int, int>>;

// A chain 0 - 1 - ... - 7 by 1-hop predecessors and one left edge 6 <- 1.
io::LaneGraph ChainGraph() {
  io::LaneGraph g;
  g.ctrs = io::MatrixXfR::Zero(8, 2);
  g.feats = io::MatrixXfR::Zero(8, 2);
  for (int i = 1; i < 8; ++i) {
    g.pre[0].u.push_back(i);
    g.pre[0].v.push_back(i - 1);
  }
  g.left.u = {6};
  g.left.v = {1};
  return g;
}

TEST(MapRowsTest, HandWorkedTwoBlockPlan) {
  // Read {3, 6}: S2 = {3, 6}; N(S2) = {2} (pre of 3), {5, 1} (pre, left of
  // 6), so S1 = {1, 2, 3, 5, 6}; N(S1) adds 0 and 4: S0 = {0..6}; 7 unused.
  Tape<float> tape;
  const std::vector<int32_t> read = {3, 6};
  const MapRowPlan plan = PlanMapRows(&tape, ChainGraph(), read, 2);
  EXPECT_EQ(plan.order, (std::vector<int32_t>{3, 6, 1, 2, 5, 0, 4}));
  EXPECT_EQ(plan.rows, (std::vector<int>{7, 5, 2}));
  ASSERT_EQ(plan.relations.size(), 2u);
  // New numbers: 3->0 6->1 1->2 2->3 5->4 0->5 4->6.
  const int pre1 = 0, left = 2 * io::kNumDilations;
  EXPECT_EQ(plan.relations[0].num_nodes, 7);
  EXPECT_EQ(plan.relations[0].num_targets, 5);
  EXPECT_EQ(EdgesOf(plan.relations[0], pre1), (Edges{{0, 3}, {1, 4}, {2, 5}, {3, 2}, {4, 6}}));
  EXPECT_EQ(EdgesOf(plan.relations[0], left), (Edges{{1, 2}}));
  EXPECT_EQ(plan.relations[1].num_nodes, 5);
  EXPECT_EQ(plan.relations[1].num_targets, 2);
  EXPECT_EQ(EdgesOf(plan.relations[1], pre1), (Edges{{0, 3}, {1, 4}}));
  EXPECT_EQ(EdgesOf(plan.relations[1], left), (Edges{{1, 2}}));
  for (int r = 0; r < kNumLaneRelations; ++r) {
    if (r == pre1 || r == left) continue;
    EXPECT_EQ(plan.relations[0].relations[r].edges, 0) << r;
  }
}

TEST(MapRowsTest, NothingReadComputesNothing) {
  Tape<float> tape;
  const MapRowPlan plan = PlanMapRows(&tape, ChainGraph(), {}, 2);
  EXPECT_TRUE(plan.order.empty());
  EXPECT_EQ(plan.rows, (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(plan.relations[0].num_nodes, 0);
}

TEST(MapRowsTest, AllReadKeepsTheOrderAndEveryEdge) {
  Tape<float> tape;
  const std::vector<int32_t> read = {0, 1, 2, 3, 4, 5, 6, 7};
  const MapRowPlan plan = PlanMapRows(&tape, ChainGraph(), read, 2);
  EXPECT_EQ(plan.order, read);
  EXPECT_EQ(plan.rows, (std::vector<int>{8, 8, 8}));
  EXPECT_EQ(plan.relations[1].relations[0].edges, 7);
}

TEST(MapRowsDeathTest, ReadRowsMustAscendInsideTheGraph) {
  Tape<float> tape;
  const std::vector<int32_t> unsorted = {4, 2}, outside = {8};
  EXPECT_DEATH(PlanMapRows(&tape, ChainGraph(), unsorted, 2), "read rows must ascend: 4 then 2");
  EXPECT_DEATH(PlanMapRows(&tape, ChainGraph(), outside, 2), "read row 8 outside \\[0, 8\\)");
}

}  // namespace
}  // namespace ssli::nets
