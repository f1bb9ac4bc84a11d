// SPEC §1 lane graph (LaneGCN): lanes whose centerline bounding box (in the
// target frame) meets [-box, box]^2, one node per centerline segment
// (ctr = midpoint, feat = segment vector), per-node turn/control/intersect,
// pre/suc edges inside and across lanes dilated to exactly 1, 2, 4, 8, 16,
// 32 hops, and left/right edges to the nearest node of the neighbour lane
// (or of that lane's predecessor/successor lanes) within cross_distance whose
// direction differs by less than cross_angle.
//
//   ssli::io::LaneGraph graph;
//   ssli::io::BuildLaneGraph(map, frame, ssli::io::LaneGraphOptions{}, &graph);
#pragma once

#include "io/scene_tensors.h"
#include "io/vector_map.h"

namespace ssli::io {

struct LaneGraphOptions {
  double box = 100.0;
  double cross_distance = 6.0;
  double cross_angle_deg = 45.0;
};

void BuildLaneGraph(const VectorMap& map, const TargetFrame& frame, const LaneGraphOptions& options,
                    LaneGraph* graph);

// Nodes reachable from each node by a walk of exactly 2^i one-hop edges, for
// i = 0..5, computed by repeated squaring of the one-hop relation (LaneGCN's
// sparse matrix powers). `one_hop` gives u <- v pairs; results keep that
// orientation, sorted by (u, v), without duplicates.
std::array<EdgeList, kNumDilations> DilateEdges(const EdgeList& one_hop, int num_nodes);

}  // namespace ssli::io
