// Converts a SUMO road network (.net.xml) into an Argoverse-style VectorMap
// (SPEC §1 map fields).
//
//  - Lanes: every lane of a normal or internal (junction) edge that permits a
//    motor vehicle (passenger, truck, bus, ... by allow/disallow). Sidewalks,
//    bike-only lanes, crossings and walking areas are left out: Argoverse
//    maps have no sidewalks, and bicycles and pedestrians are tracked but
//    not lane-matched.
//  - Centerline: the lane's shape, in travel direction. A normal lane longer
//    than max_lane_length is cut into equal pieces (all lanes of one edge into
//    the same number, so piece i neighbours piece i); each piece is resampled
//    to points_per_lane points equally spaced by arc length (Argoverse v1
//    lanes have 10). Internal lanes are one piece each.
//  - predecessor/successor: every <connection>: fromLane -> via (when the
//    connection goes through an internal lane) or -> toLane; consecutive
//    pieces of a lane are chained.
//  - l_neighbor_id/r_neighbor_id: lanes of the same edge with index +1 / -1
//    (SUMO lane 0 is the rightmost), when both are map lanes.
//  - Internal lanes: is_intersection; turn_direction from the connection's
//    dir (l, L -> LEFT; r, R -> RIGHT; else NONE); has_traffic_control when
//    the connection has a `tl` (a later part of a split internal lane
//    inherits both from the part before it). The last piece of a normal lane
//    with a signalised outgoing connection is has_traffic_control too (it
//    ends at a stop line governed by the signal).
//  - Ids: sequential int64 from 1 in file order; `mapping` records which
//    SUMO lane and piece each id came from.
//
//   ssli::io::VectorMap map;
//   std::vector<ssli::tools::SumoLaneMapping> mapping;
//   if (!ssli::tools::ConvertSumoNetToVectorMap("grid.net.xml", {}, "SUMO_GRID", &map, &mapping,
//                                         &error)) LOG(FATAL) << error;
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/vector_map.h"

namespace ssli::tools {

struct SumoNetConversionOptions {
  // Normal lanes longer than this (m) are split into pieces; <= 0: never split.
  double max_lane_length = 20.0;
  // Points per centerline piece, equally spaced by arc length; 0 keeps SUMO's
  // shape points (duplicates removed).
  int points_per_lane = 10;
  // Centerline points are rounded to this grid (m; 0 = no rounding): SUMO
  // shapes have 1 cm precision, and short numbers keep the XML small.
  double coordinate_resolution = 0.001;

  bool IsValid(std::string* error) const;
};

struct SumoLaneMapping {
  int64_t lane_id = 0;
  std::string sumo_lane;  // e.g. "A0B0_1", ":B0_3_0"
  int piece = 0;          // 0-based along the lane
  int pieces = 1;
};

// False with "<path>:<line>: <problem>" for unreadable XML, malformed
// shapes or indices, or a connection naming an unknown lane.
bool ConvertSumoNetToVectorMap(const std::string& net_path, const SumoNetConversionOptions& options,
                               const std::string& city, io::VectorMap* map,
                               std::vector<SumoLaneMapping>* mapping, std::string* error);

// Same, from XML text in memory (`display_path` is used in messages).
bool ConvertSumoNetXmlToVectorMap(const std::string& xml, const std::string& display_path,
                                  const SumoNetConversionOptions& options, const std::string& city,
                                  io::VectorMap* map, std::vector<SumoLaneMapping>* mapping,
                                  std::string* error);

// "lane_id,sumo_lane,piece,pieces" lines with a header (atomic write).
bool WriteLaneMappingCsv(const std::vector<SumoLaneMapping>& mapping, const std::string& path,
                         std::string* error);

// True if a lane with these SUMO allow/disallow attributes (either may be
// empty = absent) permits at least one motor-vehicle class.
bool PermitsMotorVehicles(const std::string& allow, const std::string& disallow);

}  // namespace ssli::tools
