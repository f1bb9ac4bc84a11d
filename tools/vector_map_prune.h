// Cuts a VectorMap down to the lanes near some areas, e.g. the scenes of a
// small test fixture, so the committed map stays small.
//
//   std::vector<ssli::io::Box2d> areas = {{{-150, -150}, {150, 150}}};
//   ssli::io::VectorMap small = ssli::tools::PruneVectorMap(map, areas);
#pragma once

#include <vector>

#include "io/vector_map.h"

namespace ssli::tools {

// Keeps (in order) every lane whose centerline bounding box intersects one of
// `areas`; predecessor, successor and neighbour references to dropped lanes
// are removed, so the result has no dangling ids. city is kept.
io::VectorMap PruneVectorMap(const io::VectorMap& map, const std::vector<io::Box2d>& areas);

}  // namespace ssli::tools
