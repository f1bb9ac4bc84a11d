// LaneGCN's MapNet (SPEC §5): input MLPs on each lane node's centre and
// segment vector, then residual LaneConv blocks; each block sums the node's
// own linear map and the maps of its pre/suc neighbours at 1, 2, 4, 8, 16, 32
// hops and of its left/right neighbours (GraphConv, one fused GEMM), then
// GroupNorm, ReLU, a Linear + GroupNorm, the residual and a ReLU.
//
// The 15 LaneConv weights of block i (LaneGCN's fuse["ctr"][i],
// fuse["pre0"][i], ..., fuse["right"][i]) are one stored tensor
// "map_net.fuse.relations.<i>.weight" of n x 15n whose column blocks are, in
// order: ctr, pre0..pre5, suc0..suc5, left, right (LaneRelations order).
//
//   MapNet map(&layout, "map_net", config);
//   GraphRelations rel = MakeLaneRelations(&tape, batch.graph);
//   Var<float> nodes = map.Forward(params, ctrs, feats, rel);   // (M, 128)
//
// With a MapRowPlan (map_rows.h) each block computes only the rows a later
// block or M2A reads.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/scene_tensors.h"
#include "nets/basic_layers.h"
#include "nets/net_config.h"
#include "nets/ops_graph.h"

namespace ssli::nets {

// The 14 relations of a lane graph in weight-block order: pre at 1..32 hops,
// suc at 1..32 hops, left, right.
inline constexpr int kNumLaneRelations = 2 * io::kNumDilations + 2;
std::array<const io::EdgeList*, kNumLaneRelations> LaneRelationEdges(const io::LaneGraph& graph);
template <typename T>
GraphRelations MakeLaneRelations(Tape<T>* tape, const io::LaneGraph& graph);

class MapNet : public Layer {
 public:
  MapNet(ParameterLayout* layout, const std::string& name, const NetConfig& config);
  // ctrs, feats: (M, 2) node centres and segment vectors -> (M, map_width).
  template <typename T>
  Var<T> Forward(const Parameters<T>& p, const Var<T>& ctrs, const Var<T>& feats,
                 const GraphRelations& relations) const;
  // The same with one graph per block (map_rows.h): block k maps
  // relations[k].num_nodes rows to its first relations[k].num_targets, so
  // the output has relations.back().num_targets rows.
  template <typename T>
  Var<T> Forward(const Parameters<T>& p, const Var<T>& ctrs, const Var<T>& feats,
                 std::span<const GraphRelations> block_relations) const;
  int num_blocks() const { return static_cast<int>(blocks_.size()); }

 private:
  struct Block {
    ParameterId relations;  // n x 15n
    ParameterId norm_gamma, norm_beta;
    std::optional<LinearGn> ctr2;
  };
  LinearLayer input0_, seg0_;
  LinearGn input2_, seg2_;
  std::vector<Block> blocks_;
};

}  // namespace ssli::nets
