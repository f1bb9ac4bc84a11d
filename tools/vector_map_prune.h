// Cuts a VectorMap down to the lanes near some areas, e.g. the scenes of a
// small test fixture, so the committed map stays small.
//
//   std::vector<ssli::Box2d> areas = {{{-150, -150}, {150, 150}}};
//   ssli::VectorMap small = ssli::PruneVectorMap(map, areas);
#pragma once

#include <vector>

#include "io/vector_map.h"

namespace ssli {

// Keeps (in order) every lane whose centerline bounding box intersects one of
// `areas`; predecessor, successor and neighbour references to dropped lanes
// are removed, so the result has no dangling ids. city is kept.
VectorMap PruneVectorMap(const VectorMap& map, const std::vector<Box2d>& areas);

}  // namespace ssli
