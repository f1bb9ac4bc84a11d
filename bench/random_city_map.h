// A random city-sized vector map for the map benchmarks: `num_lanes` lanes,
// 10-40 m polylines of 1-6 segments, uniformly over a square of `city_size`
// metres, with every attribute kind (turn, control, intersection,
// neighbours, one or two successors) so the XML reader and the lane-graph
// builder do their full work. Links join lanes by index, not by geometry.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <utility>

#include "io/vector_map.h"

namespace ssli::bench {

inline io::VectorMap RandomCityMap(int num_lanes, double city_size, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> position(0.0, city_size), length(10.0, 40.0),
      heading(-M_PI, M_PI), bend(-0.3, 0.3), unit(0.0, 1.0);
  std::uniform_int_distribution<int> segments(1, 6), turn(0, 2), lane_index(0, num_lanes - 1);
  const int64_t first_id = 9000000;
  io::VectorMap map;
  map.city = "PIT";
  for (int i = 0; i < num_lanes; ++i) {
    io::Lane lane;
    lane.id = first_id + i;
    Eigen::Vector2d p(position(rng), position(rng));
    double theta = heading(rng);
    const int n = segments(rng);
    const double step = length(rng) / n;
    lane.centerline.push_back(p);
    for (int s = 0; s < n; ++s) {
      p += step * Eigen::Vector2d(std::cos(theta), std::sin(theta));
      lane.centerline.push_back(p);
      theta += bend(rng);
    }
    lane.turn_direction = static_cast<io::TurnDirection>(turn(rng));
    lane.has_traffic_control = unit(rng) < 0.2;
    lane.is_intersection = unit(rng) < 0.2;
    if (unit(rng) < 0.5) lane.l_neighbor_id = first_id + lane_index(rng);
    if (unit(rng) < 0.5) lane.r_neighbor_id = first_id + lane_index(rng);
    lane.predecessors = {first_id + (i + num_lanes - 1) % num_lanes};
    lane.successors = {first_id + (i + 1) % num_lanes};
    if (unit(rng) < 0.3) lane.successors.push_back(first_id + lane_index(rng));
    map.AddLane(std::move(lane));
  }
  return map;
}

}  // namespace ssli::bench
