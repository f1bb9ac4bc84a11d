#include "interact/lane_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace ssli::interact {

double AngleDifference(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2.0 * std::numbers::pi);
  if (d > std::numbers::pi) d = 2.0 * std::numbers::pi - d;
  return d;
}

namespace {

// Squared distance from p to the segment [a, b].
double SquaredDistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double u = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return (a + u * ab - p).squaredNorm();
}

}  // namespace

int MatchLane(const io::VectorMap& map, const Eigen::Vector2d& position,
              std::optional<double> heading, double max_distance, double max_angle_deg,
              std::vector<int>* scratch) {
  std::vector<int> local;
  std::vector<int>& hits = scratch ? *scratch : local;
  const Eigen::Vector2d reach(max_distance, max_distance);
  map.LanesInBox(io::Box2d{position - reach, position + reach}, &hits);
  const double max_d2 = max_distance * max_distance;
  const double max_angle = max_angle_deg * std::numbers::pi / 180.0;
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const int index : hits) {
    const io::Lane& lane = map.lane(index);
    for (size_t k = 0; k + 1 < lane.centerline.size(); ++k) {
      const Eigen::Vector2d& a = lane.centerline[k];
      const Eigen::Vector2d& b = lane.centerline[k + 1];
      const double d2 = SquaredDistanceToSegment(position, a, b);
      if (d2 > max_d2) continue;
      if (heading) {
        const Eigen::Vector2d ab = b - a;
        if (ab.squaredNorm() == 0.0) continue;
        if (!(AngleDifference(std::atan2(ab.y(), ab.x()), *heading) < max_angle)) continue;
      }
      if (d2 < best_d2 || (d2 == best_d2 && lane.id < map.lane(best).id)) {
        best = index;
        best_d2 = d2;
      }
    }
  }
  return best;
}

}  // namespace ssli::interact
