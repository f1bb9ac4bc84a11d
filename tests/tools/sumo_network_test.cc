// Builds the hand-written arterial with netconvert (~1 s) and checks the
// topology its plain XML was written for, through the converted map.
#include "tools/sumo_network.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <gtest/gtest.h>

#include "tools/sumo_net_to_vector_map.h"
#include "tools/turn_bay_jogs.h"

namespace ssli::tools {
namespace {

class ArterialTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists("/usr/bin/netconvert")) GTEST_SKIP() << "SUMO not installed";
    dir_ = ::testing::TempDir() + "/ssli_arterial_test";
    std::filesystem::remove_all(dir_);
    std::string net, error;
    ASSERT_TRUE(BuildSumoNetwork(NetworkKind::kArterial, NetworkOptions{}, dir_, &net, &error))
        << error;
    SumoNetConversionOptions options;
    options.max_lane_length = 0.0;  // one map lane per SUMO lane
    options.points_per_lane = 0;
    std::vector<SumoLaneMapping> mapping;
    ASSERT_TRUE(ConvertSumoNetToVectorMap(net, options, "SUMO_ARTERIAL", &map_, &mapping, &error))
        << error;
    for (const SumoLaneMapping& m : mapping) id_[m.sumo_lane] = m.lane_id;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  const io::Lane& L(const std::string& sumo_lane) { return *map_.FindLane(id_.at(sumo_lane)); }
  // SUMO lanes two links downstream (through the junction's internal lane).
  std::vector<std::string> Through(const std::string& sumo_lane) {
    std::map<int64_t, std::string> name;
    for (const auto& [n, id] : id_) name[id] = n;
    std::vector<std::string> out;
    for (int64_t via : L(sumo_lane).successors)
      for (int64_t next : map_.FindLane(via)->successors) out.push_back(name[next]);
    return out;
  }

  std::string dir_;
  io::VectorMap map_;
  std::map<std::string, int64_t> id_;
};

TEST_F(ArterialTest, MergesBaysAndWideningsAreWiredAsDesigned) {
  using S = std::vector<std::string>;
  // Lane 0 of every edge is the sidewalk (not a map lane).
  EXPECT_EQ(id_.count("eb0_0"), 0u);
  // The on-ramp feeds the acceleration lane eb3_1, which ends at D1.
  EXPECT_EQ(Through("ramp_on_1"), S{"eb3_1"});
  EXPECT_TRUE(L("eb3_1").successors.empty());
  EXPECT_EQ(Through("eb3_2"), S{"eb4_1"});
  EXPECT_EQ(Through("eb3_4"), S{"eb4_3"});
  // The left-turn bay eb1_4 is entered by lane changes only (jog removed).
  EXPECT_EQ(Through("eb0_3"), S{"eb1_3"});
  EXPECT_TRUE(L("eb1_4").predecessors.empty());
  EXPECT_EQ(L("eb1_4").r_neighbor_id, std::optional<int64_t>(id_.at("eb1_3")));
  // Westbound widening at D2: both lanes go straight, the new one is on the right.
  EXPECT_EQ(Through("wb2_1"), S{"wb3_2"});
  EXPECT_EQ(Through("wb2_2"), S{"wb3_3"});
  EXPECT_TRUE(L("wb3_1").predecessors.empty());
  // The bay at J1 turns left through a signalised junction lane; J2 is a
  // priority junction.
  const io::Lane& left_turn = *map_.FindLane(L("eb1_4").successors.at(0));
  EXPECT_TRUE(left_turn.is_intersection);
  EXPECT_EQ(left_turn.turn_direction, io::TurnDirection::kLeft);
  EXPECT_TRUE(left_turn.has_traffic_control);
  for (int64_t via : L("eb4_1").successors) EXPECT_FALSE(map_.FindLane(via)->has_traffic_control);

  // Rebuilt networks carry no jog links any more.
  std::vector<ConnectionDeletion> jogs;
  std::string xml, error;
  ASSERT_TRUE(FindTurnBayJogs(
      [&] {
        std::ifstream in(dir_ + "/arterial.net.xml");
        return std::string(std::istreambuf_iterator<char>(in), {});
      }(),
      "arterial.net.xml", &jogs, &error))
      << error;
  EXPECT_TRUE(jogs.empty());
}

}  // namespace
}  // namespace ssli::tools
