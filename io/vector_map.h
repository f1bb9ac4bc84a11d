// An Argoverse v1 vector map (SPEC §1): lanes with centerlines in travel
// direction, predecessor/successor links, left/right neighbours, turn
// direction, intersection and traffic-control flags, plus a spatial index so
// "lanes whose centerline bounding box meets this box" does not scan every
// lane (a city map has ~10^4 lanes).
//
//   ssli::io::VectorMap map;
//   std::string error;
//   if (!ssli::io::ReadVectorMapXml("grid.xml", &map, &error)) LOG(FATAL) << error;
//   std::vector<int> hits;
//   map.LanesInBox(ssli::io::Box2d{{-100, -100}, {100, 100}}, &hits);  // indices
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace ssli::io {

enum class TurnDirection : uint8_t { kNone = 0, kLeft = 1, kRight = 2 };
const char* TurnDirectionName(TurnDirection turn);  // "NONE", "LEFT", "RIGHT"

// Axis-aligned box, min <= max componentwise.
struct Box2d {
  Eigen::Vector2d min;
  Eigen::Vector2d max;
  bool Intersects(const Box2d& other) const {
    return min.x() <= other.max.x() && other.min.x() <= max.x() && min.y() <= other.max.y() &&
           other.min.y() <= max.y();
  }
};

struct Lane {
  int64_t id = 0;
  std::vector<Eigen::Vector2d> centerline;  // >= 2 points, travel direction
  bool has_traffic_control = false;
  TurnDirection turn_direction = TurnDirection::kNone;
  bool is_intersection = false;
  std::optional<int64_t> l_neighbor_id;
  std::optional<int64_t> r_neighbor_id;
  std::vector<int64_t> predecessors;  // file order
  std::vector<int64_t> successors;    // file order

  bool operator==(const Lane&) const = default;
};

// Lanes are stored in insertion order; ids are unique. The spatial index is
// rebuilt lazily on the first query after a change (queries are const and
// thread-safe once built; call BuildIndex() before sharing across threads).
class VectorMap {
 public:
  std::string city;  // informational; Argoverse maps are per city

  // Adds a lane; CHECK-fails on a duplicate id (readers validate first).
  void AddLane(Lane lane);
  int NumLanes() const { return static_cast<int>(lanes_.size()); }
  const Lane& lane(int index) const { return lanes_[index]; }
  const std::vector<Lane>& lanes() const { return lanes_; }
  // Index of the lane with this id, or -1.
  int IndexOf(int64_t id) const;
  const Lane* FindLane(int64_t id) const;

  // Appends to `indices` (cleared first) the index of every lane whose
  // centerline bounding box intersects `box`, in increasing index order.
  void LanesInBox(const Box2d& box, std::vector<int>* indices) const;
  void BuildIndex() const;

  bool operator==(const VectorMap& other) const { return lanes_ == other.lanes_; }

 private:
  std::vector<Lane> lanes_;
  std::unordered_map<int64_t, int> index_of_id_;
  // Spatial index, implementation in vector_map.cc.
  mutable bool index_built_ = false;
  mutable std::vector<Box2d> lane_boxes_;
  mutable Eigen::Vector2d grid_origin_ = Eigen::Vector2d::Zero();
  mutable double cell_size_ = 50.0;
  mutable int grid_nx_ = 0, grid_ny_ = 0;
  mutable std::vector<int> cell_start_;  // CSR over cells, size nx*ny+1
  mutable std::vector<int> cell_lanes_;
};

// Argoverse v1 vector-map XML (SPEC §1). Errors name the file, the line
// and the problem: dangling node or lane references, lanes with < 2 points,
// malformed attributes, duplicate ids. *map is replaced only on success;
// map->city comes from the root's optional city attribute, else from an
// Argoverse file name (pruned_argoverse_<CITY>_<id>_vector_map.xml).
bool ReadVectorMapXml(const std::string& path, VectorMap* map, std::string* error);
// Writes nodes (ids assigned in lane order) then ways; coordinates with
// enough digits that ReadVectorMapXml(WriteVectorMapXml(m)) == m exactly.
bool WriteVectorMapXml(const VectorMap& map, const std::string& path, std::string* error);

}  // namespace ssli::io
