#include "nets/map_rows.h"

#include <array>

#include "nets/map_net.h"

namespace ssli::nets {

template <typename T>
MapRowPlan PlanMapRows(Tape<T>* tape, const io::LaneGraph& graph,
                       std::span<const int32_t> read_rows, int blocks) {
  CHECK(blocks >= 0 && blocks < 127) << "MapNet blocks " << blocks;
  const int m = graph.num_nodes();
  const std::array<const io::EdgeList*, kNumLaneRelations> edges = LaneRelationEdges(graph);
  // depth[v] = the largest k with v in S_k, -1 when MapNet never needs v.
  std::vector<int8_t> depth(m, -1);
  for (size_t i = 0; i < read_rows.size(); ++i) {
    const int32_t r = read_rows[i];
    CHECK(r >= 0 && r < m) << "read row " << r << " outside [0, " << m << ")";
    CHECK(i == 0 || r > read_rows[i - 1])
        << "read rows must ascend: " << read_rows[i - 1] << " then " << r;
    depth[r] = static_cast<int8_t>(blocks);
  }
  // Pass k adds N(S_k) to S_{k-1}; S_k is final once the passes above ran.
  for (int k = blocks; k >= 1; --k) {
    for (const io::EdgeList* rel : edges) {
      for (int e = 0; e < rel->size(); ++e) {
        if (depth[rel->u[e]] >= k && depth[rel->v[e]] < k - 1) {
          depth[rel->v[e]] = static_cast<int8_t>(k - 1);
        }
      }
    }
  }
  MapRowPlan plan;
  plan.rows.assign(blocks + 1, 0);
  std::vector<int32_t> position(m, -1);
  for (int d = blocks; d >= 0; --d) {
    for (int v = 0; v < m; ++v) {
      if (depth[v] != d) continue;
      position[v] = static_cast<int32_t>(plan.order.size());
      plan.order.push_back(v);
    }
    for (int k = 0; k <= d; ++k) plan.rows[k] = static_cast<int>(plan.order.size());
  }
  for (int k = 0; k < blocks; ++k) {
    std::array<io::EdgeList, kNumLaneRelations> kept;
    std::array<const io::EdgeList*, kNumLaneRelations> kept_ptrs;
    for (int r = 0; r < kNumLaneRelations; ++r) {
      const io::EdgeList& rel = *edges[r];
      for (int e = 0; e < rel.size(); ++e) {
        if (depth[rel.u[e]] < k + 1) continue;
        kept[r].u.push_back(position[rel.u[e]]);
        kept[r].v.push_back(position[rel.v[e]]);
      }
      kept_ptrs[r] = &kept[r];
    }
    plan.relations.push_back(MakeGraphRelations(tape, plan.rows[k], plan.rows[k + 1], kept_ptrs));
  }
  return plan;
}

template MapRowPlan PlanMapRows(Tape<float>*, const io::LaneGraph&, std::span<const int32_t>, int);
template MapRowPlan PlanMapRows(Tape<double>*, const io::LaneGraph&, std::span<const int32_t>, int);

}  // namespace ssli::nets
