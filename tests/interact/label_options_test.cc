#include "interact/label_options.h"

#include <functional>

#include <gtest/gtest.h>

#include "interact/label_classes.h"

namespace ssli::interact {
namespace {

TEST(LabelOptionsTest, DefaultsAreTheSpecValues) {
  const LabelOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  EXPECT_EQ(o.min_future_steps, 10);
  EXPECT_EQ(o.interaction_distance, 5.0);
  EXPECT_EQ(o.oncoming_angle_deg, 135.0);
  EXPECT_EQ(o.closing_step, 29);
  EXPECT_EQ(o.lane_match_distance, 3.0);
  EXPECT_EQ(o.lane_match_angle_deg, 45.0);
  EXPECT_EQ(o.corridor_length, 60.0);
  EXPECT_EQ(o.range_gap_future_step, 20);
  EXPECT_EQ(o.ti_weak_distance, 3.0);
  EXPECT_EQ(o.smoother.smoothness_weight, 30.0);
  EXPECT_EQ(o.frame_mode, io::FrameMode::kRobust);
}

TEST(LabelOptionsTest, RejectsBadValuesWithTheFieldName) {
  const std::vector<std::pair<std::function<void(LabelOptions*)>, std::string>> cases = {
      {[](LabelOptions* o) { o->interaction_distance = 0; }, "interaction_distance"},
      {[](LabelOptions* o) { o->min_future_steps = 31; }, "min_future_steps"},
      {[](LabelOptions* o) { o->closing_step = 19; }, "closing_step"},
      {[](LabelOptions* o) { o->oncoming_angle_deg = 200; }, "oncoming_angle_deg"},
      {[](LabelOptions* o) { o->turn_angle_deg = 10; }, "straight_angle_deg"},
      {[](LabelOptions* o) { o->cd_edge_mid = 4; }, "cd_edge"},
      {[](LabelOptions* o) { o->ti_lane_half_width = 6; }, "ti_lane_half_width"},
      {[](LabelOptions* o) { o->corridor_length = -1; }, "corridor_length"},
      {[](LabelOptions* o) { o->smoother.last_step = 19; }, "whole track"},
      {[](LabelOptions* o) { o->smoother.huber_delta = 0; }, "huber_delta"},
      {[](LabelOptions* o) { o->lane_match_distance = std::nan(""); }, "lane_match_distance"},
  };
  for (const auto& [mutate, field] : cases) {
    LabelOptions o;
    mutate(&o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error)) << field;
    EXPECT_NE(error.find(field), std::string::npos) << error;
    EXPECT_EQ(error.rfind("LabelOptions: ", 0), 0u) << error;
  }
}

TEST(LabelClassesTest, NamesRoundTripAndMatchTheDumpSpelling) {
  EXPECT_STREQ(IntentName(Intent::kLaneChange), "Lane-change");
  EXPECT_STREQ(IntentName(Intent::kLeftTurnWaiting), "Left-turn-waiting");
  for (int i = 0; i < kNumIntents; ++i) {
    Intent parsed;
    ASSERT_TRUE(ParseIntent(IntentName(static_cast<Intent>(i)), &parsed));
    EXPECT_EQ(static_cast<int>(parsed), i);
  }
  Intent parsed;
  EXPECT_FALSE(ParseIntent("left-turn", &parsed));
  EXPECT_STREQ(InteractionName(Interaction::kLeftTurnFollow), "left-turn-follow");
  EXPECT_EQ(static_cast<int>(Interaction::kWeak), 4);
  EXPECT_STREQ(CdClassName(3), ">15");
  EXPECT_STREQ(DmClassName(kDmSteady), "steady");
}

}  // namespace
}  // namespace ssli::interact
