#include "tools/vector_map_prune.h"

#include <algorithm>
#include <set>

namespace ssli::tools {

io::VectorMap PruneVectorMap(const io::VectorMap& map, const std::vector<io::Box2d>& areas) {
  std::set<int> keep;
  std::vector<int> hits;
  for (const io::Box2d& area : areas) {
    map.LanesInBox(area, &hits);
    keep.insert(hits.begin(), hits.end());
  }
  std::set<int64_t> kept_ids;
  for (int i : keep) kept_ids.insert(map.lane(i).id);
  auto kept = [&](int64_t id) { return kept_ids.count(id) > 0; };
  io::VectorMap out;
  out.city = map.city;
  for (int i : keep) {
    io::Lane lane = map.lane(i);
    std::erase_if(lane.predecessors, [&](int64_t id) { return !kept(id); });
    std::erase_if(lane.successors, [&](int64_t id) { return !kept(id); });
    if (lane.l_neighbor_id && !kept(*lane.l_neighbor_id)) lane.l_neighbor_id.reset();
    if (lane.r_neighbor_id && !kept(*lane.r_neighbor_id)) lane.r_neighbor_id.reset();
    out.AddLane(std::move(lane));
  }
  return out;
}

}  // namespace ssli::tools
