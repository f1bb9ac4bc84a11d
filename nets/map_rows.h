// Which lane nodes MapNet must compute so that the rows M2A reads are exact.
//
// In the SPEC §5 network (no A2M / M2M) MapNet's output is read only by M2A,
// i.e. at the lane nodes within 12 m of an actor (~42 % of a SUMO scene's
// nodes). A LaneConv block's output row u depends on its input rows u and
// N(u), the sources of u's edges in all 14 relations, so with B blocks
//
//   S_B = the rows read,   S_{k-1} = S_k ∪ N(S_k)   (k = B..1),
//
// block k - 1 needs to produce S_k from S_{k-1}, and the input MLPs need S_0
// (both are nested: S_B ⊆ ... ⊆ S_0). The plan numbers the nodes so that
// every S_k is a prefix (S_B first, then S_{B-1} \ S_B, ..., each in
// ascending node order), and gives each block a rectangular graph
// (ops_graph.h: inputs S_{k-1}, outputs the prefix S_k) whose edges keep
// their original order, so every row is the same sum as on the full graph.
//
//   MapRowPlan plan = PlanMapRows(&tape, batch.graph, m2a_pairs.used_context, 2);
//   // rows of the MapNet input: batch.graph.ctrs rows plan.order[0 .. plan.rows[0])
//   Var<float> lanes = map_net.Forward(params, ctrs, feats, plan.relations);
//   // lanes row i = node plan.order[i] for i < plan.rows.back() (= the rows read, ascending)
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "io/scene_tensors.h"
#include "nets/ops_graph.h"

namespace ssli::nets {

struct MapRowPlan {
  // Position -> lane node of the batch; the first rows[0] are S_0.
  std::vector<int32_t> order;
  // rows[k] = |S_k| for k = 0..blocks (non-increasing).
  std::vector<int> rows;
  // Block k: inputs rows[k], targets rows[k + 1], edges renumbered by `order`.
  std::vector<GraphRelations> relations;
};

// `read_rows`: the lane nodes whose MapNet output is used, ascending and
// distinct (CHECKed). Memory of the relations lives until tape->Reset().
template <typename T>
MapRowPlan PlanMapRows(Tape<T>* tape, const io::LaneGraph& graph,
                       std::span<const int32_t> read_rows, int blocks);

}  // namespace ssli::nets
