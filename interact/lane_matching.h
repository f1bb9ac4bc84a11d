// SPEC §1 lane matching: which lane an agent is on at one step.
//
// Among the centerline segments within `max_distance` (inclusive) of the
// position whose direction differs from the agent's heading by less than
// `max_angle_deg`, the nearest one's lane; equal distances go to the lowest
// lane id. A static agent (no heading) skips the direction test. Zero-length
// segments have no direction and never match a moving agent.
//
//   std::vector<int> scratch;
//   const int lane = ssli::interact::MatchLane(map, p, heading, 3.0, 45.0, &scratch);
//   if (lane >= 0) use(map.lane(lane));   // -1: unmatched
//
// The caller picks the position (raw where observed, smoothed where bridged:
// LabelPosition) and the whole-track smoothed heading at that step.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "io/vector_map.h"

namespace ssli::interact {

// Returns the map index (not the id) of the matched lane, or -1. `heading`
// is in radians, city frame; std::nullopt for a static agent. `scratch`
// (optional) avoids an allocation per call.
int MatchLane(const io::VectorMap& map, const Eigen::Vector2d& position,
              std::optional<double> heading, double max_distance, double max_angle_deg,
              std::vector<int>* scratch = nullptr);

// Absolute difference of two angles (radians) wrapped into [0, pi].
double AngleDifference(double a, double b);

}  // namespace ssli::interact
