#include "io/lane_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

#include <glog/logging.h>

namespace ssli::io {
namespace {

struct LaneNodes {
  int lane_index;  // into the map
  int first_node;  // node range [first_node, first_node + count)
  int count;
};

// Composes relation `a` (sorted CSR by u) with itself: u <- w if u <- v in a
// and v <- w in a.
EdgeList Compose(const EdgeList& a, int num_nodes) {
  std::vector<int> start(num_nodes + 1, 0);
  for (int e = 0; e < a.size(); ++e) ++start[a.u[e] + 1];
  for (int n = 0; n < num_nodes; ++n) start[n + 1] += start[n];
  EdgeList out;
  std::vector<int32_t> row;
  for (int u = 0; u < num_nodes; ++u) {
    row.clear();
    for (int e = start[u]; e < start[u + 1]; ++e) {
      const int v = a.v[e];
      for (int f = start[v]; f < start[v + 1]; ++f) row.push_back(a.v[f]);
    }
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    for (int32_t w : row) {
      out.u.push_back(u);
      out.v.push_back(w);
    }
  }
  return out;
}

EdgeList SortedUnique(const EdgeList& edges) {
  std::vector<std::pair<int32_t, int32_t>> pairs(edges.size());
  for (int e = 0; e < edges.size(); ++e) pairs[e] = {edges.u[e], edges.v[e]};
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  EdgeList out;
  out.u.reserve(pairs.size());
  out.v.reserve(pairs.size());
  for (auto [u, v] : pairs) out.u.push_back(u), out.v.push_back(v);
  return out;
}

double AngleBetween(float ax, float ay, float bx, float by) {
  double d = std::abs(std::atan2(ay, ax) - std::atan2(by, bx));
  if (d > std::numbers::pi) d = std::abs(d - 2 * std::numbers::pi);
  return d;
}

}  // namespace

std::array<EdgeList, kNumDilations> DilateEdges(const EdgeList& one_hop, int num_nodes) {
  std::array<EdgeList, kNumDilations> out;
  out[0] = SortedUnique(one_hop);
  for (int i = 1; i < kNumDilations; ++i) out[i] = Compose(out[i - 1], num_nodes);
  return out;
}

void BuildLaneGraph(const VectorMap& map, const TargetFrame& frame, const LaneGraphOptions& options,
                    LaneGraph* graph) {
  *graph = LaneGraph();
  // City-aligned query box containing the rotated frame square.
  const double r = options.box * std::sqrt(2.0) + 1e-6;
  std::vector<int> candidates;
  map.LanesInBox(Box2d{frame.origin - Eigen::Vector2d(r, r), frame.origin + Eigen::Vector2d(r, r)},
                 &candidates);

  // Keep lanes whose frame bounding box meets [-box, box]^2 (LaneGCN rule).
  std::vector<LaneNodes> lanes;
  std::vector<std::vector<Eigen::Vector2d>> frame_lines;
  int num_nodes = 0;
  for (int index : candidates) {
    const Lane& lane = map.lane(index);
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(lane.centerline.size());
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const auto& p : lane.centerline) {
      pts.push_back(frame.ToFrame(p));
      lo = lo.cwiseMin(pts.back());
      hi = hi.cwiseMax(pts.back());
    }
    if (hi.x() < -options.box || lo.x() > options.box || hi.y() < -options.box ||
        lo.y() > options.box)
      continue;
    const int count = static_cast<int>(pts.size()) - 1;
    lanes.push_back({index, num_nodes, count});
    frame_lines.push_back(std::move(pts));
    num_nodes += count;
  }

  graph->ctrs.resize(num_nodes, 2);
  graph->feats.resize(num_nodes, 2);
  graph->turn = MatrixXfR::Zero(num_nodes, 2);
  graph->control.resize(num_nodes, 1);
  graph->intersect.resize(num_nodes, 1);
  graph->lane_id.resize(num_nodes);
  std::unordered_map<int64_t, int> kept_of_id;  // lane id -> position in `lanes`
  for (int k = 0; k < static_cast<int>(lanes.size()); ++k) {
    const Lane& lane = map.lane(lanes[k].lane_index);
    kept_of_id[lane.id] = k;
    const auto& pts = frame_lines[k];
    for (int s = 0; s < lanes[k].count; ++s) {
      const int n = lanes[k].first_node + s;
      const Eigen::Vector2d mid = 0.5 * (pts[s] + pts[s + 1]);
      const Eigen::Vector2d seg = pts[s + 1] - pts[s];
      graph->ctrs.row(n) << float(mid.x()), float(mid.y());
      graph->feats.row(n) << float(seg.x()), float(seg.y());
      if (lane.turn_direction == TurnDirection::kLeft) graph->turn(n, 0) = 1;
      if (lane.turn_direction == TurnDirection::kRight) graph->turn(n, 1) = 1;
      graph->control(n, 0) = lane.has_traffic_control ? 1.f : 0.f;
      graph->intersect(n, 0) = lane.is_intersection ? 1.f : 0.f;
      graph->lane_id[n] = lane.id;
    }
  }

  // One-hop pre/suc: inside lanes, and across lanes end -> start.
  EdgeList pre, suc;
  for (int k = 0; k < static_cast<int>(lanes.size()); ++k) {
    const LaneNodes& ln = lanes[k];
    for (int s = 1; s < ln.count; ++s) {
      pre.u.push_back(ln.first_node + s), pre.v.push_back(ln.first_node + s - 1);
      suc.u.push_back(ln.first_node + s - 1), suc.v.push_back(ln.first_node + s);
    }
    const Lane& lane = map.lane(ln.lane_index);
    for (int64_t id : lane.predecessors) {
      auto it = kept_of_id.find(id);
      if (it == kept_of_id.end()) continue;
      const LaneNodes& p = lanes[it->second];
      pre.u.push_back(ln.first_node), pre.v.push_back(p.first_node + p.count - 1);
    }
    for (int64_t id : lane.successors) {
      auto it = kept_of_id.find(id);
      if (it == kept_of_id.end()) continue;
      suc.u.push_back(ln.first_node + ln.count - 1), suc.v.push_back(lanes[it->second].first_node);
    }
  }
  graph->pre = DilateEdges(pre, num_nodes);
  graph->suc = DilateEdges(suc, num_nodes);

  // Left/right: nearest node among the neighbour lane and its pre/suc lanes.
  const double max_angle = options.cross_angle_deg * std::numbers::pi / 180.0;
  std::vector<int> target_lanes;
  auto add_cross_edges = [&](int k, const std::optional<int64_t>& neighbour, EdgeList* edges) {
    if (!neighbour) return;
    target_lanes.clear();
    auto it = kept_of_id.find(*neighbour);
    if (it == kept_of_id.end()) return;  // LaneGCN: the neighbour itself must be in the graph
    target_lanes.push_back(it->second);
    const Lane& nb = map.lane(lanes[it->second].lane_index);
    for (int64_t id : nb.predecessors)
      if (auto p = kept_of_id.find(id); p != kept_of_id.end()) target_lanes.push_back(p->second);
    for (int64_t id : nb.successors)
      if (auto p = kept_of_id.find(id); p != kept_of_id.end()) target_lanes.push_back(p->second);
    std::sort(target_lanes.begin(), target_lanes.end());
    target_lanes.erase(std::unique(target_lanes.begin(), target_lanes.end()), target_lanes.end());
    const LaneNodes& ln = lanes[k];
    for (int s = 0; s < ln.count; ++s) {
      const int u = ln.first_node + s;
      double best = std::numeric_limits<double>::infinity();
      int best_v = -1;
      for (int t : target_lanes) {
        for (int q = 0; q < lanes[t].count; ++q) {
          const int v = lanes[t].first_node + q;
          const double d = (graph->ctrs.row(u) - graph->ctrs.row(v)).norm();
          if (d < best || (d == best && v < best_v)) best = d, best_v = v;
        }
      }
      if (best_v < 0 || !(best < options.cross_distance)) continue;
      if (AngleBetween(graph->feats(u, 0), graph->feats(u, 1), graph->feats(best_v, 0),
                       graph->feats(best_v, 1)) >= max_angle)
        continue;
      edges->u.push_back(u), edges->v.push_back(best_v);
    }
  };
  for (int k = 0; k < static_cast<int>(lanes.size()); ++k) {
    const Lane& lane = map.lane(lanes[k].lane_index);
    add_cross_edges(k, lane.l_neighbor_id, &graph->left);
    add_cross_edges(k, lane.r_neighbor_id, &graph->right);
  }
}

}  // namespace ssli::io
