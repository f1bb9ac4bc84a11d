// VectorMap storage and spatial index (SPEC §1). Index results are checked
// against hand-worked boxes and against a brute-force scan over every lane's
// centerline bounding box, computed here independently of the index.
#include "io/vector_map.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ssli::io {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

Lane MakeLane(int64_t id, std::vector<Eigen::Vector2d> centerline) {
  Lane lane;
  lane.id = id;
  lane.centerline = std::move(centerline);
  return lane;
}

Box2d MakeBox(double x0, double y0, double x1, double y1) { return Box2d{{x0, y0}, {x1, y1}}; }

std::vector<int> Query(const VectorMap& map, const Box2d& box) {
  std::vector<int> hits = {-42};  // must be cleared by LanesInBox
  map.LanesInBox(box, &hits);
  return hits;
}

// Second method: every lane's box from its points, tested one by one.
std::vector<int> BruteForce(const VectorMap& map, const Box2d& box) {
  std::vector<int> hits;
  for (int i = 0; i < map.NumLanes(); ++i) {
    const auto& c = map.lane(i).centerline;
    double x0 = c[0].x(), x1 = c[0].x(), y0 = c[0].y(), y1 = c[0].y();
    for (const Eigen::Vector2d& p : c) {
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y());
      y1 = std::max(y1, p.y());
    }
    if (box.min.x() <= x1 && x0 <= box.max.x() && box.min.y() <= y1 && y0 <= box.max.y()) {
      hits.push_back(i);
    }
  }
  return hits;
}

// 10-40 m polylines (1-6 gently bending segments) scattered over 5 km x 5 km.
VectorMap RandomCityMap(int num_lanes, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> position(0.0, 5000.0), length(10.0, 40.0),
      heading(-M_PI, M_PI), bend(-0.3, 0.3);
  std::uniform_int_distribution<int> segments(1, 6);
  VectorMap map;
  for (int i = 0; i < num_lanes; ++i) {
    Eigen::Vector2d p(position(rng), position(rng));
    double theta = heading(rng);
    const int n = segments(rng);
    const double step = length(rng) / n;
    std::vector<Eigen::Vector2d> centerline = {p};
    for (int s = 0; s < n; ++s) {
      p += step * Eigen::Vector2d(std::cos(theta), std::sin(theta));
      centerline.push_back(p);
      theta += bend(rng);
    }
    map.AddLane(MakeLane(9000000 + 3 * i, std::move(centerline)));
  }
  return map;
}

// Four lanes with boxes worked out by hand:
//   0: id 10, box [0,10] x [0,5]        (an L shape)
//   1: id 20, box [20,30] x [20,25]
//   2: id 30, box [-5,40] x [8,8]       (horizontal: zero height)
//   3: id 40, box [100,100] x [100,100.5] (vertical: zero width)
VectorMap HandMap() {
  VectorMap map;
  map.AddLane(MakeLane(10, {{0, 0}, {10, 0}, {10, 5}}));
  map.AddLane(MakeLane(20, {{20, 20}, {30, 25}}));
  map.AddLane(MakeLane(30, {{-5, 8}, {40, 8}}));
  map.AddLane(MakeLane(40, {{100, 100}, {100, 100.5}}));
  return map;
}

TEST(VectorMapTest, TurnDirectionNamesAreArgoverseSpelling) {
  EXPECT_STREQ(TurnDirectionName(TurnDirection::kNone), "NONE");
  EXPECT_STREQ(TurnDirectionName(TurnDirection::kLeft), "LEFT");
  EXPECT_STREQ(TurnDirectionName(TurnDirection::kRight), "RIGHT");
}

TEST(VectorMapTest, LanesKeepInsertionOrderAndAreFoundById) {
  const VectorMap map = HandMap();
  ASSERT_EQ(map.NumLanes(), 4);
  EXPECT_EQ(map.lane(2).id, 30);
  EXPECT_EQ(map.IndexOf(10), 0);
  EXPECT_EQ(map.IndexOf(40), 3);
  EXPECT_EQ(map.IndexOf(11), -1);
  ASSERT_NE(map.FindLane(20), nullptr);
  EXPECT_EQ(map.FindLane(20)->centerline[1], Eigen::Vector2d(30, 25));
  EXPECT_EQ(map.FindLane(-1), nullptr);
}

TEST(VectorMapDeathTest, AddLaneRejectsDuplicateIdAndShortCenterline) {
  VectorMap map = HandMap();
  EXPECT_DEATH(map.AddLane(MakeLane(20, {{0, 0}, {1, 1}})), "duplicate lane id 20");
  EXPECT_DEATH(map.AddLane(MakeLane(50, {{0, 0}})), "lane 50 needs >= 2 centerline points");
}

TEST(VectorMapTest, LanesInBoxOnHandMap) {
  const VectorMap map = HandMap();
  EXPECT_THAT(Query(map, MakeBox(-1, -1, 1, 1)), ElementsAre(0));
  EXPECT_THAT(Query(map, MakeBox(11, 0, 19, 7)), IsEmpty());  // between 0, 1 and below 2
  EXPECT_THAT(Query(map, MakeBox(0, 0, 40, 30)), ElementsAre(0, 1, 2));
  EXPECT_THAT(Query(map, MakeBox(30, 25, 200, 200)), ElementsAre(1, 3));  // corner touch of 1
  EXPECT_THAT(Query(map, MakeBox(-1000, -1000, 1000, 1000)), ElementsAre(0, 1, 2, 3));
}

TEST(VectorMapTest, DegenerateBoxesFollowClosedIntervals) {
  const VectorMap map = HandMap();
  EXPECT_THAT(Query(map, MakeBox(10, 5, 10, 5)), ElementsAre(0));  // point on a box corner
  EXPECT_THAT(Query(map, MakeBox(15, 8, 15, 8)), ElementsAre(2));  // point on the flat lane
  EXPECT_THAT(Query(map, MakeBox(15, 7.999, 15, 7.9999)), IsEmpty());
  EXPECT_THAT(Query(map, MakeBox(0, -10, 0, 100)), ElementsAre(0, 2));  // zero-width line
  EXPECT_THAT(Query(map, MakeBox(100, 100.25, 100, 100.25)), ElementsAre(3));
  EXPECT_THAT(Query(map, MakeBox(100.0001, 100.25, 100.0001, 100.25)), IsEmpty());
}

TEST(VectorMapTest, BoxesOutsideTheMapAreEmpty) {
  const VectorMap map = RandomCityMap(2000, 7);
  for (const Box2d& box : {MakeBox(-300, -300, -100, 5300), MakeBox(5100, -300, 5300, 5300),
                           MakeBox(-300, -300, 5300, -100), MakeBox(-300, 5100, 5300, 5300),
                           MakeBox(1e9, 1e9, 2e9, 2e9), MakeBox(-2e9, -2e9, -1e9, -1e9)}) {
    EXPECT_THAT(Query(map, box), IsEmpty());
  }
  // Far beyond both ends at once: everything.
  EXPECT_EQ(Query(map, MakeBox(-1e9, -1e9, 1e9, 1e9)).size(), 2000u);
}

TEST(VectorMapTest, InfiniteNanAndEmptyMapQueries) {
  const VectorMap map = HandMap();
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(Query(map, MakeBox(-inf, -inf, inf, inf)), ElementsAre(0, 1, 2, 3));
  EXPECT_THAT(Query(map, MakeBox(-inf, 7, inf, 9)), ElementsAre(2));
  EXPECT_THAT(Query(map, MakeBox(nan, 0, 10, 10)), IsEmpty());
  EXPECT_THAT(Query(VectorMap(), MakeBox(-inf, -inf, inf, inf)), IsEmpty());
}

TEST(VectorMapTest, LanesInBoxMatchesBruteForceOnRandomCityMap) {
  const VectorMap map = RandomCityMap(10000, 20240601);
  map.BuildIndex();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> center(-500.0, 5500.0),
      log_size(std::log(0.01), std::log(2000.0));
  size_t total_hits = 0;
  int empty_boxes = 0;
  for (int q = 0; q < 1000; ++q) {
    const Eigen::Vector2d c(center(rng), center(rng));
    const Eigen::Vector2d half(std::exp(log_size(rng)) / 2, std::exp(log_size(rng)) / 2);
    const Box2d box{c - half, c + half};
    const std::vector<int> expected = BruteForce(map, box);
    ASSERT_EQ(Query(map, box), expected) << "box " << q;
    total_hits += expected.size();
    empty_boxes += expected.empty();
  }
  // The comparison covered both empty and crowded boxes. Expected hits per
  // box ~ density 4e-4 / m^2 * E[(side + ~20 m lane)]^2 ~ 4e-4 * 184^2 * 0.7
  // (share of centers inside the map) ~ 9.5, i.e. ~9500 in all.
  EXPECT_GT(total_hits, 5000u);
  EXPECT_GT(empty_boxes, 50);
  EXPECT_LT(empty_boxes, 950);
}

TEST(VectorMapTest, LaneCrossingManyCellsIsReportedOnce) {
  VectorMap map = RandomCityMap(3000, 5);
  std::vector<Eigen::Vector2d> diagonal;
  for (int k = 0; k <= 50; ++k) diagonal.emplace_back(100.0 * k, 100.0 * k);
  map.AddLane(MakeLane(1, diagonal));
  const int long_lane = map.NumLanes() - 1;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> along(0.0, 5000.0), size(1.0, 800.0);
  for (int q = 0; q < 300; ++q) {
    const double t = along(rng);
    const Box2d box = MakeBox(t - size(rng), t - size(rng), t + size(rng), t + size(rng));
    const std::vector<int> hits = Query(map, box);
    ASSERT_EQ(hits, BruteForce(map, box));
    EXPECT_EQ(std::count(hits.begin(), hits.end(), long_lane), 1);
    EXPECT_TRUE(std::adjacent_find(hits.begin(), hits.end(), std::greater_equal<int>()) ==
                hits.end());
  }
  // The long lane's bounding box is the whole map: a box in the empty upper
  // left corner, far from the centerline itself, still meets it.
  EXPECT_THAT(Query(map, MakeBox(4990, 1, 4991, 2)), ::testing::Contains(long_lane));
}

TEST(VectorMapTest, IndexIsRebuiltAfterAddLane) {
  VectorMap map = HandMap();
  const Box2d box = MakeBox(50, 50, 60, 60);
  EXPECT_THAT(Query(map, box), IsEmpty());
  map.AddLane(MakeLane(50, {{55, 55}, {70, 70}}));
  EXPECT_THAT(Query(map, box), ElementsAre(4));
  // A copy carries a valid index of its own.
  const VectorMap copy = map;
  EXPECT_THAT(Query(copy, MakeBox(69, 69, 69, 69)), ElementsAre(4));
}

TEST(VectorMapTest, UnusualExtentsStillMatchBruteForce) {
  // Every lane a repeated single point: zero mean extent.
  VectorMap points;
  for (int i = 0; i < 50; ++i) points.AddLane(MakeLane(i, {{i % 7, i % 5}, {i % 7, i % 5}}));
  // Coordinates whose spread overflows a double.
  VectorMap huge;
  huge.AddLane(MakeLane(1, {{-1e308, -1e308}, {-0.9e308, -1e308}}));
  huge.AddLane(MakeLane(2, {{1e308, 1e308}, {0.9e308, 1e308}}));
  huge.AddLane(MakeLane(3, {{0, 0}, {1, 1}}));
  // A few far-away outliers around a dense block: cells must grow, not explode.
  VectorMap outliers = RandomCityMap(500, 3);
  outliers.AddLane(MakeLane(-1, {{-1e7, -1e7}, {-1e7 + 10, -1e7}}));
  outliers.AddLane(MakeLane(-2, {{1e7, 1e7}, {1e7, 1e7 + 10}}));
  struct Case {
    const VectorMap* map;
    double lo, hi;  // range of the random box corners, suited to the map
  };
  std::mt19937_64 rng(17);
  for (const Case& c : {Case{&points, -1.0, 8.0}, Case{&huge, -1.5e308, 1.5e308},
                        Case{&outliers, -1.2e7, 1.2e7}, Case{&outliers, -100.0, 5100.0}}) {
    std::uniform_real_distribution<double> corner(c.lo, c.hi);
    for (int q = 0; q < 200; ++q) {
      // Corners drawn independently, so some boxes are inverted (min > max).
      const Box2d box = MakeBox(corner(rng), corner(rng), corner(rng), corner(rng));
      ASSERT_EQ(Query(*c.map, box), BruteForce(*c.map, box));
    }
  }
  EXPECT_THAT(Query(huge, MakeBox(0.5, 0.5, 0.5, 0.5)), ElementsAre(2));
  EXPECT_THAT(Query(outliers, MakeBox(1e7, 1e7 + 5, 1e7, 1e7 + 5)), ElementsAre(501));
}

}  // namespace
}  // namespace ssli::io
