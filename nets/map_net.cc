#include "nets/map_net.h"

#include "nets/ops_basic.h"
#include "nets/ops_linear.h"
#include "nets/ops_norm.h"
#include "nets/ops_rows.h"

namespace ssli::nets {

std::array<const io::EdgeList*, kNumLaneRelations> LaneRelationEdges(const io::LaneGraph& graph) {
  std::array<const io::EdgeList*, kNumLaneRelations> relations;
  for (int i = 0; i < io::kNumDilations; ++i) {
    relations[i] = &graph.pre[i];
    relations[io::kNumDilations + i] = &graph.suc[i];
  }
  relations[2 * io::kNumDilations] = &graph.left;
  relations[2 * io::kNumDilations + 1] = &graph.right;
  return relations;
}

template <typename T>
GraphRelations MakeLaneRelations(Tape<T>* tape, const io::LaneGraph& graph) {
  return MakeGraphRelations(tape, graph.num_nodes(), LaneRelationEdges(graph));
}

MapNet::MapNet(ParameterLayout* layout, const std::string& name, const NetConfig& config)
    : Layer(layout, name),
      input0_(layout, name + ".input.0", 2, config.map_width),
      seg0_(layout, name + ".seg.0", 2, config.map_width),
      input2_(layout, name + ".input.2", config.map_width, config.map_width, /*relu=*/false),
      // feat = relu(input + seg): seg's GroupNorm adds the input branch, then ReLU.
      seg2_(layout, name + ".seg.2", config.map_width, config.map_width, /*relu=*/true) {
  const int n = config.map_width;
  for (int i = 0; i < config.map_blocks; ++i) {
    const std::string id = std::to_string(i);
    Block block;
    // Each column block is an nn.Linear(n, n, bias=False): fan_in n.
    block.relations = layout->Add(name + ".fuse.relations." + id + ".weight", n,
                                  (kNumLaneRelations + 1) * n, Init::kKaimingUniform, n);
    block.norm_gamma = layout->Add(name + ".fuse.norm." + id + ".weight", 1, n, Init::kOnes);
    block.norm_beta = layout->Add(name + ".fuse.norm." + id + ".bias", 1, n, Init::kZeros);
    // LaneGCN's ctr2 has act=False; the ReLU after the residual is fused here.
    block.ctr2.emplace(layout, name + ".fuse.ctr2." + id, n, n, /*relu=*/true);
    blocks_.push_back(std::move(block));
  }
  Finish(layout);
}

template <typename T>
Var<T> MapNet::Forward(const Parameters<T>& p, const Var<T>& ctrs, const Var<T>& feats,
                       const GraphRelations& relations) const {
  const std::vector<GraphRelations> same(blocks_.size(), relations);
  return Forward(p, ctrs, feats, std::span<const GraphRelations>(same));
}

template <typename T>
Var<T> MapNet::Forward(const Parameters<T>& p, const Var<T>& ctrs, const Var<T>& feats,
                       std::span<const GraphRelations> block_relations) const {
  CHECK_EQ(block_relations.size(), blocks_.size()) << "one graph per MapNet block";
  Tape<T>* tape = ctrs.tape();
  const Var<T> input = input2_.Forward(p, input0_.ForwardRelu(p, ctrs));
  Var<T> feat = seg2_.Forward(p, seg0_.ForwardRelu(p, feats), input);
  GroupNormOptions relu;
  relu.relu = true;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    const Block& block = blocks_[i];
    const GraphRelations& relations = block_relations[i];
    CHECK_EQ(feat.rows(), relations.num_nodes) << "MapNet block " << i;
    SumTerms<T> conv;
    conv.Graph(feat, p.OnTape(tape, block.relations), relations);
    const Var<T> h = NormalizedSum(conv, p.OnTape(tape, block.norm_gamma),
                                   p.OnTape(tape, block.norm_beta), relu);
    // The residual of the rows this block outputs (a prefix of its inputs).
    const Var<T> residual =
        relations.num_targets == feat.rows() ? feat : SliceRows(feat, 0, relations.num_targets);
    feat = block.ctr2->Forward(p, h, residual);
  }
  return feat;
}

template GraphRelations MakeLaneRelations(Tape<float>*, const io::LaneGraph&);
template GraphRelations MakeLaneRelations(Tape<double>*, const io::LaneGraph&);
template Var<float> MapNet::Forward(const Parameters<float>&, const Var<float>&, const Var<float>&,
                                    const GraphRelations&) const;
template Var<double> MapNet::Forward(const Parameters<double>&, const Var<double>&,
                                     const Var<double>&, const GraphRelations&) const;
template Var<float> MapNet::Forward(const Parameters<float>&, const Var<float>&, const Var<float>&,
                                    std::span<const GraphRelations>) const;
template Var<double> MapNet::Forward(const Parameters<double>&, const Var<double>&,
                                     const Var<double>&, std::span<const GraphRelations>) const;

}  // namespace ssli::nets
