// An Argoverse 2 motion-forecasting map (log_map_archive_<id>.json, one per
// scenario, beside its parquet) as the SPEC §1 vector map.
//
// The JSON (argoverse/av2-api map/lane_segment.py LaneSegment.from_dict) has
// "lane_segments": {id: {id, centerline [{x,y,z}], left_lane_boundary,
// right_lane_boundary, is_intersection, lane_type, left_neighbor_id,
// right_neighbor_id, predecessors, successors, ...}}, plus drivable areas
// and pedestrian crossings (not read). Every lane segment (VEHICLE, BUS and
// BIKE lanes alike, as av2-api's map keeps them) becomes a Lane with the
// segment's centerline (x, y), its links and its is_intersection flag. AV2
// has no turn_direction and no traffic-control flag: they are NONE / false.
// The archive is cut around one scenario, so links to segments outside it
// are dropped (a lane at the edge has no successor in this map).
//
//   ssli::io::VectorMap map;
//   if (!ssli::io::ReadAv2MapJson(path, &map, &error)) ...   // "<path>: <problem>"
#pragma once

#include <string>

#include "io/vector_map.h"

namespace ssli::io {

// *map is replaced only on success; map->city is left empty (the scenario
// names the city). False with "<path>: <problem>" for unreadable or
// malformed JSON, a segment without id or a centerline of < 2 points, or a
// repeated id.
bool ReadAv2MapJson(const std::string& path, VectorMap* map, std::string* error);

// "<dir>/log_map_archive_<id>.json" for "<dir>/scenario_<id>.parquet"; empty
// if `scenario_path` is not named like that.
std::string Av2MapPathForScenario(const std::string& scenario_path);

}  // namespace ssli::io
