#include "interact/lane_corridor.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include <glog/logging.h>

namespace ssli::interact {
namespace {

// SPEC §1: a corridor passes into `next` only if it has no turn, or `from`
// is a turn lane with the same turn direction.
bool MayPass(const io::Lane& from, const io::Lane& next) {
  return next.turn_direction == io::TurnDirection::kNone ||
         (from.turn_direction != io::TurnDirection::kNone &&
          next.turn_direction == from.turn_direction);
}

void SortUnique(std::vector<int>* v) {
  std::sort(v->begin(), v->end());
  v->erase(std::unique(v->begin(), v->end()), v->end());
}

}  // namespace

LaneCorridors::LaneCorridors(const io::VectorMap& map, double length)
    : map_(map), length_(length), lane_length_(map.NumLanes(), -1.0) {
  CHECK_GE(length, 0.0);
}

double LaneCorridors::LaneLength(int lane) const {
  double& cached = lane_length_[lane];
  if (cached < 0) {
    const io::Lane& l = map_.lane(lane);
    cached = 0.0;
    for (size_t k = 0; k + 1 < l.centerline.size(); ++k)
      cached += (l.centerline[k + 1] - l.centerline[k]).norm();
  }
  return cached;
}

bool LaneCorridors::Contains(const std::vector<int>& sorted, int lane) {
  return std::binary_search(sorted.begin(), sorted.end(), lane);
}

void LaneCorridors::Walk(int start, bool ahead, std::vector<int>* out) const {
  // Dijkstra on the gap between the start lane's end (start) and a lane's
  // beginning (end): 0 for a direct successor (predecessor), plus the length
  // of every lane passed through.
  using Entry = std::pair<double, int>;  // (gap, lane)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  std::unordered_map<int, double> best;
  auto relax = [&](int from, double gap) {
    const io::Lane& l = map_.lane(from);
    for (const int64_t id : ahead ? l.successors : l.predecessors) {
      const int next = map_.IndexOf(id);
      if (next < 0 || next == start || !MayPass(l, map_.lane(next)) || gap > length_) continue;
      auto it = best.find(next);
      if (it != best.end() && it->second <= gap) continue;
      best[next] = gap;
      queue.push({gap, next});
    }
  };
  relax(start, 0.0);
  while (!queue.empty()) {
    const auto [gap, lane] = queue.top();
    queue.pop();
    if (best[lane] < gap) continue;  // stale entry
    out->push_back(lane);
    relax(lane, gap + LaneLength(lane));
  }
}

std::vector<int> LaneCorridors::ComputeCorridor(int lane) const {
  std::vector<int> lanes = {lane};
  Walk(lane, /*ahead=*/true, &lanes);
  Walk(lane, /*ahead=*/false, &lanes);
  SortUnique(&lanes);
  return lanes;
}

const std::vector<int>& LaneCorridors::Corridor(int lane) {
  CHECK(lane >= 0 && lane < map_.NumLanes()) << "lane index " << lane;
  auto it = cache_[kCorridor].find(lane);
  if (it == cache_[kCorridor].end())
    it = cache_[kCorridor].emplace(lane, ComputeCorridor(lane)).first;
  return it->second;
}

int LaneCorridors::Neighbour(int lane, bool right) const {
  const io::Lane& l = map_.lane(lane);
  const std::optional<int64_t>& id = right ? l.r_neighbor_id : l.l_neighbor_id;
  return id ? map_.IndexOf(*id) : -1;
}

std::vector<int> LaneCorridors::ComputeNeighbourCorridors(int lane, bool right) {
  std::vector<int> out;
  // unordered_map keeps references to its values valid across inserts.
  const std::vector<int>& corridor = Corridor(lane);
  for (const int l : corridor) {
    const int n = Neighbour(l, right);
    if (n < 0) continue;
    const std::vector<int>& c = Corridor(n);
    out.insert(out.end(), c.begin(), c.end());
  }
  SortUnique(&out);
  return out;
}

std::vector<int> LaneCorridors::ComputeReach(int lane, bool right) {
  std::vector<int> reached;
  const std::vector<int>& corridor = Corridor(lane);
  for (const int l : corridor) {
    // Follow the neighbour chain; a malformed map may loop, so stop at a
    // lane already reached.
    for (int n = Neighbour(l, right); n >= 0; n = Neighbour(n, right)) {
      if (std::find(reached.begin(), reached.end(), n) != reached.end()) break;
      reached.push_back(n);
    }
  }
  std::vector<int> out;
  for (const int n : reached) {
    const std::vector<int>& c = Corridor(n);
    out.insert(out.end(), c.begin(), c.end());
  }
  SortUnique(&out);
  return out;
}

const std::vector<int>& LaneCorridors::RightNeighbourCorridors(int lane) {
  auto it = cache_[kRightNeighbour].find(lane);
  if (it != cache_[kRightNeighbour].end()) return it->second;
  std::vector<int> value = ComputeNeighbourCorridors(lane, /*right=*/true);
  return cache_[kRightNeighbour].emplace(lane, std::move(value)).first->second;
}

const std::vector<int>& LaneCorridors::LeftNeighbourCorridors(int lane) {
  auto it = cache_[kLeftNeighbour].find(lane);
  if (it != cache_[kLeftNeighbour].end()) return it->second;
  std::vector<int> value = ComputeNeighbourCorridors(lane, /*right=*/false);
  return cache_[kLeftNeighbour].emplace(lane, std::move(value)).first->second;
}

const std::vector<int>& LaneCorridors::LeftReach(int lane) {
  auto it = cache_[kLeftReach].find(lane);
  if (it != cache_[kLeftReach].end()) return it->second;
  std::vector<int> value = ComputeReach(lane, /*right=*/false);
  return cache_[kLeftReach].emplace(lane, std::move(value)).first->second;
}

const std::vector<int>& LaneCorridors::RightReach(int lane) {
  auto it = cache_[kRightReach].find(lane);
  if (it != cache_[kRightReach].end()) return it->second;
  std::vector<int> value = ComputeReach(lane, /*right=*/true);
  return cache_[kRightReach].emplace(lane, std::move(value)).first->second;
}

}  // namespace ssli::interact
