#include "tools/sumo_incidents.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace ssli::tools {
namespace {

TEST(SumoIncidentsTest, ParsesCollisionLines) {
  std::vector<std::string> objects;
  double time = 0.0;
  ASSERT_TRUE(ParseCollisionLine(
      R"(    <collision time="272.60" type="crossing" lane=":B3_c1_0" pos="0.44" collider="car227" victim="ped90" colliderType="car" victimType="ped" colliderSpeed="6.61" victimSpeed="1.24"/>)",
      &objects, &time));
  EXPECT_DOUBLE_EQ(time, 272.6);
  EXPECT_EQ(objects, (std::vector<std::string>{"car227", "ped90"}));
  EXPECT_FALSE(ParseCollisionLine(R"(<collision-output value="c.xml"/>)", &objects, &time));
}

TEST(SumoIncidentsTest, ParsesTeleportWarnings) {
  std::string object;
  double time = 0.0;
  ASSERT_TRUE(ParseTeleportLine(
      "Warning: Teleporting vehicle 'car62'; waited too long (jam), lane='A1A2.140.00_2', "
      "time=120.60.",
      &object, &time));
  EXPECT_EQ(object, "car62");
  EXPECT_DOUBLE_EQ(time, 120.6);
  ASSERT_TRUE(ParseTeleportLine(
      "Warning: Vehicle 'truck3' ends teleporting on edge 'B1C1', time=131.00.", &object, &time));
  EXPECT_EQ(object, "truck3");
  EXPECT_DOUBLE_EQ(time, 131.0);
  EXPECT_FALSE(ParseTeleportLine(
      "Warning: Vehicle 'car2' performs emergency braking on lane 'E1_3' with decel=9.00, "
      "time=11.90.",
      &object, &time));
}

TEST(SumoIncidentsTest, FindsIncidentsInATimeRange) {
  IncidentLog log;
  log.Add("car1", IncidentKind::kCollision, 100.0);
  log.Add("car1", IncidentKind::kTeleport, 50.0);
  log.Add("ped2", IncidentKind::kCollision, 100.0);
  const Incident* first = log.Find("car1", 40.0, 200.0);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->kind, IncidentKind::kTeleport);  // the earliest
  EXPECT_DOUBLE_EQ(first->time, 50.0);
  ASSERT_NE(log.Find("car1", 60.0, 100.0), nullptr);  // inclusive ends
  EXPECT_EQ(log.Find("car1", 60.0, 99.9), nullptr);
  EXPECT_EQ(log.Find("car9", 0.0, 1e9), nullptr);
  EXPECT_EQ(log.NumIncidents(IncidentKind::kCollision), 2);
  EXPECT_EQ(log.NumObjects(IncidentKind::kTeleport), 1);
}

TEST(SumoIncidentsTest, ReadsFiles) {
  const std::string dir = ::testing::TempDir();
  const std::string collisions = dir + "/collisions_test.xml";
  const std::string sumo_log = dir + "/sumo_test.log";
  std::ofstream(collisions) << "<collisions>\n"
                               "    <collision time=\"3.10\" collider=\"a\" victim=\"b\"/>\n"
                               "</collisions>\n";
  std::ofstream(sumo_log) << "Loading done.\n"
                             "Warning: Teleporting vehicle 'c'; waited too long (jam), lane='x_0', "
                             "time=9.00.\n";
  IncidentLog log;
  std::string error;
  ASSERT_TRUE(ReadCollisionOutput(collisions, &log, &error)) << error;
  ASSERT_TRUE(ReadTeleportWarnings(sumo_log, &log, &error)) << error;
  EXPECT_NE(log.Find("a", 3.1, 3.1), nullptr);
  EXPECT_NE(log.Find("b", 3.1, 3.1), nullptr);
  EXPECT_NE(log.Find("c", 9.0, 9.0), nullptr);
  std::ofstream(collisions) << "<collision time=\"3.10\" collider=\"a\"/>\n";
  EXPECT_FALSE(ReadCollisionOutput(collisions, &log, &error));
  EXPECT_EQ(error, collisions + ":1: <collision> needs time, collider and victim attributes");
  std::filesystem::remove(collisions);
  std::filesystem::remove(sumo_log);
}

}  // namespace
}  // namespace ssli::tools
