#include "tools/driver_behaviour.h"

#include <string>

#include <gtest/gtest.h>

namespace ssli::tools {
namespace {

TEST(DriverBehaviourTest, DefaultLeavesEveryTypeUnchanged) {
  const std::vector<VehicleTypeSpec> before = DefaultVehicleTypes();
  const std::vector<VehicleTypeSpec> after = WithDriverBehaviour(before, DriverBehaviour());
  ASSERT_EQ(after.size(), before.size());
  for (size_t i = 0; i < before.size(); ++i)
    EXPECT_EQ(after[i].extra_attributes, before[i].extra_attributes) << before[i].id;
}

TEST(DriverBehaviourTest, MotorVehiclesGetSigmaAndActionStepLengthOthersKeepTheirs) {
  DriverBehaviour driver;
  driver.imperfection = 0.9;
  driver.reaction_time = 2.0;
  const std::vector<VehicleTypeSpec> types = WithDriverBehaviour(DefaultVehicleTypes(), driver);
  EXPECT_EQ(FindVehicleType(types, "car")->extra_attributes,
            "maxSpeedLat=\"1.5\" sigma=\"0.9\" actionStepLength=\"2\"");
  EXPECT_EQ(FindVehicleType(types, "truck")->extra_attributes,
            "maxSpeedLat=\"1.5\" sigma=\"0.9\" actionStepLength=\"2\"");
  EXPECT_EQ(FindVehicleType(types, "bus")->extra_attributes,
            "maxSpeedLat=\"1.5\" sigma=\"0.9\" actionStepLength=\"2\"");
  EXPECT_EQ(FindVehicleType(types, "bike")->extra_attributes, "maxSpeedLat=\"1.0\"");
  EXPECT_EQ(FindVehicleType(types, "ped")->extra_attributes, "");
}

TEST(DriverBehaviourTest, EachKnobIsWrittenOnlyWhenSet) {
  DriverBehaviour late;
  late.reaction_time = 1.0;
  EXPECT_EQ(
      FindVehicleType(WithDriverBehaviour(DefaultVehicleTypes(), late), "car")->extra_attributes,
      "maxSpeedLat=\"1.5\" actionStepLength=\"1\"");
  DriverBehaviour uneven;
  uneven.imperfection = 0.0;  // a perfect driver is a setting, not the default
  EXPECT_EQ(
      FindVehicleType(WithDriverBehaviour(DefaultVehicleTypes(), uneven), "car")->extra_attributes,
      "maxSpeedLat=\"1.5\" sigma=\"0\"");
}

TEST(DriverBehaviourTest, RefusesOutOfRangeValuesAndReactionTimesOffTheStepGrid) {
  std::string error;
  DriverBehaviour d;
  d.imperfection = 1.5;
  EXPECT_FALSE(d.IsValid(0.1, &error));
  EXPECT_NE(error.find("--driver_imperfection"), std::string::npos) << error;
  d = DriverBehaviour();
  d.reaction_time = 1.5;  // duarouter would make it 1 s
  EXPECT_FALSE(d.IsValid(0.1, &error));
  EXPECT_NE(error.find("not a whole number of seconds"), std::string::npos) << error;
  d.reaction_time = 1.0;
  EXPECT_FALSE(d.IsValid(0.3, &error));
  EXPECT_NE(error.find("not a multiple of the step length"), std::string::npos) << error;
  d.reaction_time = -1.0;
  EXPECT_FALSE(d.IsValid(0.1, &error));
  d.reaction_time = 2.0;
  EXPECT_TRUE(d.IsValid(0.1, &error)) << error;
  EXPECT_TRUE(DriverBehaviour().IsValid(0.1, &error)) << error;
}

}  // namespace
}  // namespace ssli::tools
