// SPEC §1 corridors: "the same lane" over a map of short lane segments.
//
// The corridor of lane L is L plus the lanes reached from it through
// successor links (ahead) and predecessor links (behind), passing only into
// lanes whose turn_direction is NONE or, from a turn lane, into a lane with
// the same turn_direction, and only lanes that begin within `length` metres
// of L's end (ahead) or end within `length` metres of L's start (behind),
// measured along centerlines (shortest admissible path, inclusive).
//
// On top of corridors, the neighbour sets used by SPEC §3 (lane change) and
// §4 (TI's neighbour lanes). Results are memoized per lane, so one
// LaneCorridors per scene (or per thread) answers repeated queries cheaply.
// Not thread-safe; the map must outlive it.
//
//   ssli::interact::LaneCorridors corridors(map, 60.0);
//   if (corridors.InCorridor(target_lane, other_lane)) ...        // same lane
//   if (Contains(corridors.RightNeighbourCorridors(target_lane), other_lane)) ...
//
// Lanes are map indices (VectorMap::lane(i)); links to ids missing from the
// map are ignored.
#pragma once

#include <unordered_map>
#include <vector>

#include "io/vector_map.h"

namespace ssli::interact {

class LaneCorridors {
 public:
  LaneCorridors(const io::VectorMap& map, double length);

  // Sorted lane indices of L's corridor, L included.
  const std::vector<int>& Corridor(int lane);
  bool InCorridor(int lane, int other) { return Contains(Corridor(lane), other); }

  // SPEC §4: union of the corridors of the right (left) neighbour of every
  // lane of Corridor(lane). Sorted.
  const std::vector<int>& RightNeighbourCorridors(int lane);
  const std::vector<int>& LeftNeighbourCorridors(int lane);

  // SPEC §3 rule 4: union of the corridors of every lane reached from
  // Corridor(lane) by one or more left links (LeftReach) or one or more
  // right links (RightReach). Sorted.
  const std::vector<int>& LeftReach(int lane);
  const std::vector<int>& RightReach(int lane);

  // Length of lane's centerline, metres.
  double LaneLength(int lane) const;

  static bool Contains(const std::vector<int>& sorted, int lane);

 private:
  enum Kind { kCorridor = 0, kRightNeighbour, kLeftNeighbour, kLeftReach, kRightReach, kNumKinds };
  // Lanes reached from `lane` along successors (ahead = true) or
  // predecessors, appended to *out.
  void Walk(int lane, bool ahead, std::vector<int>* out) const;
  std::vector<int> ComputeCorridor(int lane) const;
  std::vector<int> ComputeNeighbourCorridors(int lane, bool right);
  std::vector<int> ComputeReach(int lane, bool right);
  int Neighbour(int lane, bool right) const;

  const io::VectorMap& map_;
  double length_;
  mutable std::vector<double> lane_length_;  // -1 until computed
  std::unordered_map<int, std::vector<int>> cache_[kNumKinds];
};

}  // namespace ssli::interact
