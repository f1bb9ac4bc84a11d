#include "tools/vector_map_prune.h"

#include <gtest/gtest.h>

namespace ssli::tools {
namespace {

io::Lane StraightLane(int64_t id, double x0, double x1, double y) {
  io::Lane lane;
  lane.id = id;
  lane.centerline = {{x0, y}, {x1, y}};
  return lane;
}

TEST(VectorMapPruneTest, KeepsLanesInTheAreasAndDropsDanglingLinks) {
  // 1 -> 2 -> 3 along y = 0 (x in [0,10], [10,20], [200,210]); 4 is the left
  // neighbour of 3 and 3 the right neighbour of 4.
  io::VectorMap map;
  map.city = "C";
  io::Lane a = StraightLane(1, 0, 10, 0), b = StraightLane(2, 10, 20, 0),
           c = StraightLane(3, 200, 210, 0), d = StraightLane(4, 200, 210, 3.2);
  a.successors = {2};
  b.predecessors = {1};
  b.successors = {3};
  c.predecessors = {2};
  c.l_neighbor_id = 4;
  d.r_neighbor_id = 3;
  for (io::Lane* l : {&a, &b, &c, &d}) map.AddLane(*l);

  const io::VectorMap pruned = PruneVectorMap(map, {io::Box2d{{-5, -5}, {15, 5}}});
  EXPECT_EQ(pruned.city, "C");
  ASSERT_EQ(pruned.NumLanes(), 2);
  EXPECT_EQ(pruned.lane(0), a);  // untouched
  EXPECT_EQ(pruned.lane(1).id, 2);
  EXPECT_EQ(pruned.lane(1).predecessors, std::vector<int64_t>{1});
  EXPECT_TRUE(pruned.lane(1).successors.empty());  // lane 3 is gone

  const io::VectorMap far = PruneVectorMap(map, {io::Box2d{{205, 2}, {206, 4}}});
  ASSERT_EQ(far.NumLanes(), 1);
  EXPECT_EQ(far.lane(0).id, 4);
  EXPECT_FALSE(far.lane(0).r_neighbor_id.has_value());
  EXPECT_EQ(PruneVectorMap(map, {}).NumLanes(), 0);
}

}  // namespace
}  // namespace ssli::tools
