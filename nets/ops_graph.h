// The lane-graph convolution of LaneGCN's MapNet (SPEC §5 "LaneConv"):
//
//   y = x W_0^T + sum_r sum_{(u <- v) in E_r} e_u x[v] W_{r+1}^T
//
// for relations E_1..E_R (pre/suc at 6 dilations, left, right) over M nodes.
// All R + 1 weights are one stored matrix W = [W_0 | W_1 | ... | W_R]
// (out x (R+1)*in), and the op runs as *one* GEMM over all relations: each
// chunk of nodes gathers [x_u | sum_{v in E_1(u)} x_v | ...] (a compressed-row
// sum, parallel and deterministic) and multiplies it by W^T. The backward
// pass does the same on the reversed edges for dx and recomputes the chunk
// for dW, so no (M x (R+1)*in) intermediate is ever stored.
//
//   GraphRelations rel = MakeGraphRelations(&tape, num_nodes, {&pre0, ..., &right});
//   Var<float> temp = GraphConv(feat, fuse_weight, rel);  // (M x out)
#pragma once

#include <cstdint>
#include <span>

#include "io/scene_tensors.h"
#include "nets/tape.h"

namespace ssli::nets {

// One relation's edges u <- v in compressed form both ways.
struct RelationIndex {
  int64_t edges = 0;
  const int32_t* target_offsets = nullptr;  // (M+1) by u
  const int32_t* sources = nullptr;         // (edges) the v of each edge, grouped by u
  const int32_t* source_offsets = nullptr;  // (M+1) by v
  const int32_t* targets = nullptr;         // (edges) the u of each edge, grouped by v
};

struct GraphRelations {
  int num_nodes = 0;
  int num_relations = 0;
  const RelationIndex* relations = nullptr;  // (num_relations)
};

// CHECKs that every u and v lies in [0, num_nodes). Memory lives until tape->Reset().
template <typename T>
GraphRelations MakeGraphRelations(Tape<T>* tape, int num_nodes,
                                  std::span<const EdgeList* const> relations);

// x (M x in), weight (out x (R+1)*in) -> (M x out), see above.
template <typename T>
Var<T> GraphConv(const Var<T>& x, const Var<T>& weight, const GraphRelations& relations);

}  // namespace ssli::nets
