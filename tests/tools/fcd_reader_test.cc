#include "tools/fcd_reader.h"

#include <sstream>

#include <gtest/gtest.h>

namespace ssli::tools {
namespace {

// Shaped like SUMO 1.15 output: declaration, configuration comment,
// <fcd-export>, an empty self-closed step.
constexpr char kSnippet[] = R"(<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-12 10:03:39 by Eclipse SUMO sumo Version 1.15.0
<configuration>
    <fcd-output value="fcd.xml"/>
</configuration>
-->

<fcd-export xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
    <timestep time="0.00"/>
    <timestep time="0.10">
        <vehicle id="car7" x="105.20" y="33.10" angle="90.00" type="car" speed="13.20" lane="A0B0_1"/>
        <person id="ped3" x="98.00" y="-40.50" angle="180.00" speed="1.30"/>
    </timestep>
    <timestep time="0.20">
        <vehicle id="bus1" x="1.5e2" y="0.25" angle="359.99" type="bus" speed="0.00" lane=":B0_3_0"/>
        <vehicle id="car7" x="106.52" y="33.10" angle="90.00" type="car" speed="13.21" lane="A0B0_2"/>
    </timestep>
</fcd-export>
)";

TEST(FcdReaderTest, ReadsStepsObjectsAndInternsNames) {
  std::istringstream in(kSnippet);
  FcdReader reader(&in, "snippet.xml");
  FcdStep step;
  std::string error;

  ASSERT_TRUE(reader.Next(&step, &error)) << error;
  EXPECT_DOUBLE_EQ(step.time, 0.0);
  EXPECT_TRUE(step.objects.empty());

  ASSERT_TRUE(reader.Next(&step, &error)) << error;
  EXPECT_DOUBLE_EQ(step.time, 0.1);
  ASSERT_EQ(step.objects.size(), 2u);
  const FcdObject car = step.objects[0];  // a copy: Next() reuses the step
  EXPECT_EQ(reader.ObjectName(car.object), "car7");
  EXPECT_EQ(reader.TypeName(car.type), "car");
  EXPECT_EQ(reader.LaneName(car.lane), "A0B0_1");
  EXPECT_FALSE(car.is_person);
  EXPECT_DOUBLE_EQ(car.x, 105.2);
  EXPECT_DOUBLE_EQ(car.y, 33.1);
  EXPECT_DOUBLE_EQ(car.angle, 90.0);
  EXPECT_DOUBLE_EQ(car.speed, 13.2);
  const FcdObject& ped = step.objects[1];
  EXPECT_EQ(reader.ObjectName(ped.object), "ped3");
  EXPECT_TRUE(ped.is_person);
  EXPECT_EQ(ped.type, -1);  // persons carry no type attribute
  EXPECT_EQ(ped.lane, -1);
  EXPECT_DOUBLE_EQ(ped.y, -40.5);

  ASSERT_TRUE(reader.Next(&step, &error)) << error;
  EXPECT_DOUBLE_EQ(step.time, 0.2);
  ASSERT_EQ(step.objects.size(), 2u);
  EXPECT_EQ(reader.ObjectName(step.objects[0].object), "bus1");
  EXPECT_DOUBLE_EQ(step.objects[0].x, 150.0);
  EXPECT_DOUBLE_EQ(step.objects[0].angle, 359.99);
  // The same vehicle keeps its interned id; a new lane gets a new one.
  EXPECT_EQ(step.objects[1].object, car.object);
  EXPECT_EQ(reader.LaneName(step.objects[1].lane), "A0B0_2");
  EXPECT_EQ(reader.NumObjects(), 3);
  EXPECT_EQ(reader.NumTypes(), 2);
  EXPECT_EQ(reader.NumLanes(), 3);

  EXPECT_FALSE(reader.Next(&step, &error));
  EXPECT_EQ(error, "");
}

std::string FirstError(const std::string& text) {
  std::istringstream in(text);
  FcdReader reader(&in, "bad.xml");
  FcdStep step;
  std::string error;
  while (reader.Next(&step, &error)) {
  }
  return error;
}

TEST(FcdReaderTest, ReportsFileLineAndProblem) {
  EXPECT_EQ(FirstError("<fcd-export>\n<timestep time=\"1.0\">\n<vehicle id=\"a\" x=\"1\" "
                       "angle=\"0\"/>\n</timestep>\n"),
            "bad.xml:3: <vehicle> needs id, x, y and angle attributes");
  EXPECT_EQ(FirstError("<timestep time=\"1.0\">\n<vehicle id=\"a\" x=\"1\" y=\"nan\" "
                       "angle=\"0\"/>\n</timestep>\n"),
            "bad.xml:2: bad number y=\"nan\"");
  EXPECT_EQ(FirstError("<timestep time=\"1.0\"/>\n<timestep time=\"0.5\"/>\n"),
            "bad.xml:2: timestep time 0.500000 does not increase (previous 1.000000)");
  EXPECT_EQ(FirstError("<timestep time=\"1.0\">\n<vehicle id=\"a\" x=\"1\" y=\"2\" "
                       "angle=\"0\"/>\n"),
            "bad.xml:2: file ends inside a <timestep> (truncated FCD output?)");
  EXPECT_EQ(FirstError("<vehicle id=\"a\" x=\"1\" y=\"2\" angle=\"0\"/>\n"),
            "bad.xml:1: object outside a <timestep>");
}

TEST(FcdReaderTest, SplitLaneId) {
  std::string_view edge;
  int index = -1;
  ASSERT_TRUE(SplitLaneId("A0A1.140.00_3", &edge, &index));
  EXPECT_EQ(edge, "A0A1.140.00");
  EXPECT_EQ(index, 3);
  ASSERT_TRUE(SplitLaneId(":B2_12_0", &edge, &index));
  EXPECT_EQ(edge, ":B2_12");
  EXPECT_EQ(index, 0);
  EXPECT_FALSE(SplitLaneId("noindex", &edge, &index));
  EXPECT_FALSE(SplitLaneId("edge_x", &edge, &index));
}

}  // namespace
}  // namespace ssli::tools
