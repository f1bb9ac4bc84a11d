#include "tools/turn_bay_jogs.h"

#include <gtest/gtest.h>

namespace ssli::tools {
namespace {

// "a" (sidewalk + 2 lanes) widens into "bay" (sidewalk + 3 lanes): lane 2
// feeds bay lanes 2 and 3; the link into the added lane 3 is the jog. "r"
// joins "m" shifted by one lane (an on-ramp merge: no lane fans out) and "x"
// continues into two edges: neither loses a link.
constexpr char kNet[] = R"(<net>
    <edge id="a" from="A" to="S">
        <lane id="a_0" index="0" allow="pedestrian" shape="0,0 10,0"/>
        <lane id="a_1" index="1" shape="0,0 10,0"/>
        <lane id="a_2" index="2" shape="0,0 10,0"/>
    </edge>
    <edge id="bay" from="S" to="J">
        <lane id="bay_0" index="0" allow="pedestrian" shape="0,0 10,0"/>
        <lane id="bay_1" index="1" shape="0,0 10,0"/>
        <lane id="bay_2" index="2" shape="0,0 10,0"/>
        <lane id="bay_3" index="3" shape="0,0 10,0"/>
    </edge>
    <edge id="r" from="R" to="M"><lane id="r_0" index="0" shape="0,0 10,0"/><lane id="r_1" index="1" shape="0,0 10,0"/></edge>
    <edge id="m" from="M" to="Q"><lane id="m_0" index="0" shape="0,0 10,0"/><lane id="m_1" index="1" shape="0,0 10,0"/><lane id="m_2" index="2" shape="0,0 10,0"/></edge>
    <edge id="x" from="X" to="Y"><lane id="x_0" index="0" shape="0,0 10,0"/></edge>
    <edge id="y1" from="Y" to="Z"><lane id="y1_0" index="0" shape="0,0 10,0"/><lane id="y1_1" index="1" shape="0,0 10,0"/></edge>
    <edge id="y2" from="Y" to="Z"><lane id="y2_0" index="0" shape="0,0 10,0"/></edge>
    <edge id=":S_w0" function="walkingarea"><lane id=":S_w0_0" index="0" shape="0,0 1,0"/></edge>
    <connection from="a" to="bay" fromLane="1" toLane="1" via=":S_0_0" dir="s" state="M"/>
    <connection from="a" to="bay" fromLane="2" toLane="2" via=":S_0_1" dir="s" state="M"/>
    <connection from="a" to="bay" fromLane="2" toLane="3" via=":S_0_2" dir="s" state="M"/>
    <connection from="a" to=":S_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="r" to="m" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from="r" to="m" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from="x" to="y1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="x" to="y1" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from="x" to="y2" fromLane="0" toLane="0" dir="r" state="M"/>
</net>
)";

TEST(TurnBayJogsTest, DeletesOnlyTheLinkIntoTheAddedLane) {
  std::vector<ConnectionDeletion> deletions;
  std::string error;
  ASSERT_TRUE(FindTurnBayJogs(kNet, "n.net.xml", &deletions, &error)) << error;
  ASSERT_EQ(deletions.size(), 1u);
  EXPECT_EQ(deletions[0], (ConnectionDeletion{"a", "bay", 2, 3}));
}

TEST(TurnBayJogsTest, RejectsNonNetworks) {
  std::vector<ConnectionDeletion> deletions;
  std::string error;
  EXPECT_FALSE(FindTurnBayJogs("<nodes/>", "n.xml", &deletions, &error));
  EXPECT_EQ(error, "n.xml: no <net> root element");
}

}  // namespace
}  // namespace ssli::tools
