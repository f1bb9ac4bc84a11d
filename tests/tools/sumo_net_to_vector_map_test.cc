#include "tools/sumo_net_to_vector_map.h"

#include <gtest/gtest.h>

namespace ssli::tools {
namespace {

// A hand-written SUMO network: edge "in" (sidewalk + 2 lanes, east-bound)
// meets signalised junction J; lane in_1 goes straight onto "out" through
// internal lane :J_0_0; lane in_2 turns left onto "up" through a split
// internal lane :J_1_0 -> :J_2_0 (the second part after the wait point has
// no `tl` of its own). Plus a crossing and a walking area, which are not
// vehicle lanes.
constexpr char kNet[] = R"(<?xml version="1.0" encoding="UTF-8"?>
<net version="1.9">
    <edge id=":J_0" function="internal">
        <lane id=":J_0_0" index="0" speed="13.89" length="10.00" shape="95.00,-1.60 105.00,-1.60"/>
    </edge>
    <edge id=":J_1" function="internal">
        <lane id=":J_1_0" index="0" speed="8.00" length="5.00" shape="95.00,1.60 99.00,2.00"/>
    </edge>
    <edge id=":J_2" function="internal">
        <lane id=":J_2_0" index="0" speed="8.00" length="4.00" shape="99.00,2.00 101.00,3.50 101.60,5.00"/>
    </edge>
    <edge id=":J_c0" function="crossing" crossingEdges="out">
        <lane id=":J_c0_0" index="0" allow="pedestrian" speed="1.00" length="8.00" width="4.00" shape="106.00,-6.00 106.00,2.00"/>
    </edge>
    <edge id=":J_w0" function="walkingarea">
        <lane id=":J_w0_0" index="0" allow="pedestrian" speed="1.00" length="2.00" width="2.00" shape="95.00,-7.00 96.00,-7.00"/>
    </edge>
    <edge id="in" from="W" to="J" priority="1">
        <lane id="in_0" index="0" allow="pedestrian" speed="13.89" length="95.00" width="2.00" shape="0.00,-5.00 95.00,-5.00"/>
        <lane id="in_1" index="1" disallow="pedestrian" speed="13.89" length="95.00" shape="0.00,-1.60 95.00,-1.60"/>
        <lane id="in_2" index="2" disallow="pedestrian" speed="13.89" length="95.00" shape="0.00,1.60 95.00,1.60"/>
    </edge>
    <edge id="out" from="J" to="E" priority="1">
        <lane id="out_0" index="0" speed="13.89" length="95.00" shape="105.00,-1.60 200.00,-1.60"/>
    </edge>
    <edge id="up" from="J" to="N" priority="1">
        <lane id="up_0" index="0" speed="13.89" length="95.00" shape="101.60,5.00 101.60,100.00"/>
    </edge>
    <tlLogic id="J" type="static" programID="0" offset="0">
        <phase duration="30" state="GG"/>
    </tlLogic>
    <junction id="J" type="traffic_light" x="100.00" y="0.00" incLanes="in_0 in_1 in_2" intLanes=":J_0_0 :J_1_0 :J_2_0" shape="95,-6 105,-6 105,5 95,5"/>
    <connection from="in" to="out" fromLane="1" toLane="0" via=":J_0_0" tl="J" linkIndex="0" dir="s" state="O"/>
    <connection from="in" to="up" fromLane="2" toLane="0" via=":J_1_0" tl="J" linkIndex="1" dir="l" state="o"/>
    <connection from="in" to=":J_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J_0" to="out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J_1" to="up" fromLane="0" toLane="0" via=":J_2_0" dir="l" state="m"/>
    <connection from=":J_2" to="up" fromLane="0" toLane="0" dir="l" state="M"/>
</net>
)";

SumoNetConversionOptions KeepShapes() {
  SumoNetConversionOptions options;
  options.max_lane_length = 0.0;  // no splitting
  options.points_per_lane = 0;    // SUMO's own shape points
  return options;
}

TEST(SumoNetToVectorMapTest, HandWrittenJunction) {
  io::VectorMap map;
  std::vector<SumoLaneMapping> mapping;
  std::string error;
  ASSERT_TRUE(ConvertSumoNetXmlToVectorMap(kNet, "tiny.net.xml", KeepShapes(), "SUMO_TINY", &map,
                                           &mapping, &error))
      << error;
  EXPECT_EQ(map.city, "SUMO_TINY");
  // Ids in file order over vehicle lanes: :J_0_0=1 :J_1_0=2 :J_2_0=3 in_1=4
  // in_2=5 out_0=6 up_0=7 (sidewalk, crossing and walking area dropped).
  ASSERT_EQ(map.NumLanes(), 7);
  ASSERT_EQ(mapping.size(), 7u);
  const std::vector<std::string> sumo = {":J_0_0", ":J_1_0", ":J_2_0", "in_1",
                                         "in_2",   "out_0",  "up_0"};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(mapping[i].lane_id, i + 1);
    EXPECT_EQ(mapping[i].sumo_lane, sumo[i]);
    EXPECT_EQ(mapping[i].pieces, 1);
  }
  using V = std::vector<int64_t>;
  const io::Lane& straight = *map.FindLane(1);
  EXPECT_TRUE(straight.is_intersection);
  EXPECT_EQ(straight.turn_direction, io::TurnDirection::kNone);
  EXPECT_TRUE(straight.has_traffic_control);
  EXPECT_EQ(straight.predecessors, V{4});
  EXPECT_EQ(straight.successors, V{6});
  EXPECT_FALSE(straight.l_neighbor_id.has_value());

  const io::Lane& left1 = *map.FindLane(2);
  EXPECT_TRUE(left1.is_intersection);
  EXPECT_EQ(left1.turn_direction, io::TurnDirection::kLeft);
  EXPECT_TRUE(left1.has_traffic_control);
  EXPECT_EQ(left1.predecessors, V{5});
  EXPECT_EQ(left1.successors, V{3});

  const io::Lane& left2 = *map.FindLane(3);
  EXPECT_TRUE(left2.is_intersection);
  EXPECT_EQ(left2.turn_direction, io::TurnDirection::kLeft);
  EXPECT_TRUE(left2.has_traffic_control);  // inherited from :J_1_0
  EXPECT_EQ(left2.predecessors, V{2});
  EXPECT_EQ(left2.successors, V{7});
  ASSERT_EQ(left2.centerline.size(), 3u);
  EXPECT_EQ(left2.centerline[1], Eigen::Vector2d(101.0, 3.5));

  const io::Lane& in1 = *map.FindLane(4);
  EXPECT_FALSE(in1.is_intersection);
  EXPECT_EQ(in1.turn_direction, io::TurnDirection::kNone);
  EXPECT_TRUE(in1.has_traffic_control);  // ends at the signal
  EXPECT_EQ(in1.l_neighbor_id, std::optional<int64_t>(5));
  EXPECT_FALSE(in1.r_neighbor_id.has_value());  // the sidewalk is not a map lane
  EXPECT_TRUE(in1.predecessors.empty());
  EXPECT_EQ(in1.successors, V{1});
  ASSERT_EQ(in1.centerline.size(), 2u);
  EXPECT_EQ(in1.centerline[0], Eigen::Vector2d(0.0, -1.6));
  EXPECT_EQ(in1.centerline[1], Eigen::Vector2d(95.0, -1.6));

  const io::Lane& in2 = *map.FindLane(5);
  EXPECT_EQ(in2.r_neighbor_id, std::optional<int64_t>(4));
  EXPECT_FALSE(in2.l_neighbor_id.has_value());
  EXPECT_EQ(in2.successors, V{2});

  const io::Lane& out = *map.FindLane(6);
  EXPECT_FALSE(out.has_traffic_control);
  EXPECT_EQ(out.predecessors, V{1});
  EXPECT_TRUE(out.successors.empty());
  const io::Lane& up = *map.FindLane(7);
  EXPECT_EQ(up.predecessors, V{3});
  EXPECT_FALSE(up.is_intersection);
}

// One straight 2-lane edge of 100 m: with 30 m pieces it becomes 4 pieces of
// 25 m per lane, each resampled to 10 points (spacing 25/9 m), chained, with
// piece i of lane 0 the right neighbour of piece i of lane 1.
constexpr char kStraight[] = R"(<net>
    <edge id="e" from="A" to="B">
        <lane id="e_0" index="0" speed="13.89" length="100.00" shape="0.00,0.00 40.00,0.00 100.00,0.00"/>
        <lane id="e_1" index="1" speed="13.89" length="100.00" shape="0.00,3.20 100.00,3.20"/>
    </edge>
</net>
)";

TEST(SumoNetToVectorMapTest, SplitsAndResamplesLongLanes) {
  SumoNetConversionOptions options;
  options.max_lane_length = 30.0;
  options.points_per_lane = 10;
  options.coordinate_resolution = 0.0;
  io::VectorMap map;
  std::vector<SumoLaneMapping> mapping;
  std::string error;
  ASSERT_TRUE(
      ConvertSumoNetXmlToVectorMap(kStraight, "s.net.xml", options, "S", &map, &mapping, &error))
      << error;
  ASSERT_EQ(map.NumLanes(), 8);
  // Lane e_0 -> ids 1..4, e_1 -> ids 5..8.
  for (int p = 0; p < 4; ++p) {
    const io::Lane& right = *map.FindLane(1 + p);
    const io::Lane& left = *map.FindLane(5 + p);
    EXPECT_EQ(mapping[p].sumo_lane, "e_0");
    EXPECT_EQ(mapping[p].piece, p);
    EXPECT_EQ(mapping[p].pieces, 4);
    ASSERT_EQ(right.centerline.size(), 10u);
    for (int k = 0; k < 10; ++k) {
      EXPECT_NEAR(right.centerline[k].x(), 25.0 * p + 25.0 * k / 9.0, 1e-9);
      EXPECT_NEAR(right.centerline[k].y(), 0.0, 1e-12);
      EXPECT_NEAR(left.centerline[k].y(), 3.2, 1e-12);
    }
    EXPECT_EQ(right.l_neighbor_id, std::optional<int64_t>(5 + p));
    EXPECT_EQ(left.r_neighbor_id, std::optional<int64_t>(1 + p));
    if (p > 0) EXPECT_EQ(right.predecessors, std::vector<int64_t>{p});
    if (p < 3) EXPECT_EQ(right.successors, std::vector<int64_t>{p + 2});
  }
  EXPECT_TRUE(map.FindLane(1)->predecessors.empty());
  EXPECT_TRUE(map.FindLane(4)->successors.empty());
  // With the default 1 mm grid, 25/9 = 2.777... becomes 2.778.
  options.coordinate_resolution = 0.001;
  ASSERT_TRUE(
      ConvertSumoNetXmlToVectorMap(kStraight, "s.net.xml", options, "S", &map, &mapping, &error));
  EXPECT_EQ(map.FindLane(1)->centerline[1].x(), 2.778);
  EXPECT_EQ(map.FindLane(1)->centerline[2].x(), 5.556);
}

TEST(SumoNetToVectorMapTest, ErrorsNameFileAndLine) {
  const std::string bad_connection = R"(<net>
    <edge id="e" from="A" to="B">
        <lane id="e_0" index="0" shape="0,0 10,0"/>
    </edge>
    <connection from="e" to="f" fromLane="0" toLane="0"/>
</net>
)";
  io::VectorMap map;
  std::vector<SumoLaneMapping> mapping;
  std::string error;
  EXPECT_FALSE(ConvertSumoNetXmlToVectorMap(bad_connection, "b.net.xml", KeepShapes(), "B", &map,
                                            &mapping, &error));
  EXPECT_EQ(error, "b.net.xml:5: connection names unknown lane 'f_0'");
  const std::string bad_shape =
      "<net>\n<edge id=\"e\">\n<lane id=\"e_0\" index=\"0\" shape=\"0,0\"/>\n</edge>\n</net>\n";
  EXPECT_FALSE(ConvertSumoNetXmlToVectorMap(bad_shape, "c.net.xml", KeepShapes(), "C", &map,
                                            &mapping, &error));
  EXPECT_EQ(error, "c.net.xml:3: lane 'e_0': shape needs >= 2 points \"x,y x,y ...\"");
  EXPECT_FALSE(ConvertSumoNetXmlToVectorMap("<net><edge", "d.net.xml", KeepShapes(), "D", &map,
                                            &mapping, &error));
  EXPECT_EQ(error.rfind("d.net.xml:1: ", 0), 0u) << error;
}

TEST(SumoNetToVectorMapTest, PermitsMotorVehicles) {
  EXPECT_TRUE(PermitsMotorVehicles("", ""));
  EXPECT_TRUE(PermitsMotorVehicles("", "pedestrian"));
  EXPECT_TRUE(PermitsMotorVehicles("bus taxi", ""));
  EXPECT_FALSE(PermitsMotorVehicles("pedestrian", ""));
  EXPECT_FALSE(PermitsMotorVehicles("bicycle", ""));
  EXPECT_FALSE(PermitsMotorVehicles("", "all"));
  EXPECT_TRUE(PermitsMotorVehicles("all", ""));
}

}  // namespace
}  // namespace ssli::tools
