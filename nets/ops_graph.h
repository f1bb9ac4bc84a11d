// The lane-graph convolution of LaneGCN's MapNet (SPEC §5 "LaneConv"):
//
//   y = x W_0^T + sum_r sum_{(u <- v) in E_r} e_u x[v] W_{r+1}^T
//
// for relations E_1..E_R (pre/suc at 6 dilations, left, right) over M nodes.
// The output may cover only the first M_out <= M nodes (`num_targets`): a
// rectangular graph whose edges all end in [0, M_out), so that MapNet can
// compute a block only on the rows a later block or M2A reads (map_rows.h).
// All R + 1 weights are one stored matrix W = [W_0 | W_1 | ... | W_R]
// (out x (R+1)*in), and the op runs as *one* GEMM over all relations: each
// chunk of nodes gathers [x_u | sum_{v in E_1(u)} x_v | ...] (a compressed-row
// sum, parallel and deterministic) and multiplies it by W^T. The backward
// pass does the same on the reversed edges for dx and recomputes the chunk
// for dW, so no (M x (R+1)*in) intermediate is ever stored.
//
// A sparse relation -- edges into fewer than kSparseRelationFraction of the
// nodes, e.g. the 32-hop or left/right ones -- leaves the rest of its column
// block zero, so it is computed apart on the compact rows that have edges
// (segment sum, GEMM with its W_r, scatter-add; backward the same on the
// rows with outgoing edges), and an empty relation costs nothing.
// Likewise an output adjoint that is zero on most rows (MapNet's output is
// read by M2A only near the actors) is swept back from its non-zero rows
// only: dW = dy^T [x | A_1 x | ...] and dx = sum_r A_r^T (dy W_r) there.
// The sums are the same up to float rounding (the order of the terms
// changes).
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
  const int32_t* target_offsets = nullptr;  // (num_targets+1) by u
  const int32_t* sources = nullptr;         // (edges) the v of each edge, grouped by u
  const int32_t* source_offsets = nullptr;  // (M+1) by v
  const int32_t* targets = nullptr;         // (edges) the u of each edge, grouped by v
  // The same restricted to the nodes that have edges (ascending): the u with
  // an incoming edge, with offsets into `sources` (num_target_rows + 1), and
  // the v with an outgoing edge, with offsets into `targets`. Null rows =
  // not computed (the relation then always takes the dense path).
  int64_t num_target_rows = 0;
  const int32_t* target_rows = nullptr;
  const int32_t* target_row_offsets = nullptr;
  int64_t num_source_rows = 0;
  const int32_t* source_rows = nullptr;
  const int32_t* source_row_offsets = nullptr;
};

// A relation whose edges reach fewer than this fraction of the nodes (as
// targets in forward, as sources in backward) takes the sparse path. A
// compact row costs its GEMM share plus a scatter-add (~15 % more), an
// empty row of the dense path a full GEMM row: break-even near 0.85.
inline constexpr double kSparseRelationFraction = 0.75;

struct GraphRelations {
  int num_nodes = 0;    // input rows M
  int num_targets = 0;  // output rows: the first num_targets <= M nodes
  int num_relations = 0;
  const RelationIndex* relations = nullptr;  // (num_relations)
};

// CHECKs that every u lies in [0, num_targets) and every v in [0, num_nodes).
// Memory lives until tape->Reset(). Without num_targets the graph is square.
template <typename T>
GraphRelations MakeGraphRelations(Tape<T>* tape, int num_nodes,
                                  std::span<const io::EdgeList* const> relations);
template <typename T>
GraphRelations MakeGraphRelations(Tape<T>* tape, int num_nodes, int num_targets,
                                  std::span<const io::EdgeList* const> relations);

// x (M x in), weight (out x (R+1)*in) -> (num_targets x out), see above.
template <typename T>
Var<T> GraphConv(const Var<T>& x, const Var<T>& weight, const GraphRelations& relations);

}  // namespace ssli::nets
