#include "interact/interaction_section.h"

#include <cstring>

#include <gtest/gtest.h>

namespace ssli::interact {
namespace {

InteractionSection Sample() {
  InteractionSection s;
  s.intent = Intent::kLeftTurnWaiting;
  s.interactive = true;
  InteractionPair kept;
  kept.actor = 3;
  kept.d_min = 1.25;
  kept.d_min_exact = true;
  kept.t1 = 30;
  kept.t2 = 1;
  kept.oncoming = true;
  kept.kept = true;
  kept.labels[PretextTask::kRangeGap].valid = kept.labels[PretextTask::kClosestDistance].valid =
      kept.labels[PretextTask::kDirectionOfMovement].valid =
          kept.labels[PretextTask::kTypeOfInteraction].valid = true;
  kept.labels[PretextTask::kRangeGap].value = 7.5;
  kept.labels[PretextTask::kClosestDistance].value = 3;
  kept.labels.cd_distance = 16.0;
  kept.labels[PretextTask::kDirectionOfMovement].value = kDmClosing;
  kept.labels.dm_change = -2.0;
  kept.labels[PretextTask::kTypeOfInteraction].value =
      static_cast<int>(Interaction::kLeftTurnFollow);
  InteractionPair far;
  far.actor = 7;
  far.d_min = 42.0;
  s.pairs = {kept, far};
  return s;
}

TEST(InteractionSectionTest, RoundTripsExactly) {
  const InteractionSection s = Sample();
  const std::string bytes = EncodeInteractionSection(s);
  EXPECT_EQ(bytes.size(), 7u + 2 * 42u);  // header + 2 pairs of 42 bytes
  InteractionSection back;
  std::string error;
  ASSERT_TRUE(DecodeInteractionSection(bytes, &back, &error)) << error;
  EXPECT_EQ(back, s);
  InteractionSection empty;
  ASSERT_TRUE(DecodeInteractionSection(EncodeInteractionSection(empty), &back, &error));
  EXPECT_EQ(back, empty);
}

// The pair layout is a file format: written from the task table, it must
// stay byte for byte what caches hold (docs/design.md §4).
TEST(InteractionSectionTest, PairBytesKeepTheCacheLayout) {
  const std::string bytes = EncodeInteractionSection(Sample());
  const size_t pair = 7;  // version, intent, interactive, uint32 count
  int32_t actor = 0;
  std::memcpy(&actor, bytes.data() + pair, 4);
  EXPECT_EQ(actor, 3);
  EXPECT_EQ(static_cast<uint8_t>(bytes[pair + 4]), 1 | 2 | 4 | 8 | 16 | 32 | 64);  // all flags
  EXPECT_EQ(bytes[pair + 5], 30);                                                  // t1
  EXPECT_EQ(bytes[pair + 6], 1);                                                   // t2
  EXPECT_EQ(bytes[pair + 7], 3);                                                   // cd class
  EXPECT_EQ(bytes[pair + 8], kDmClosing);                                          // dm class
  EXPECT_EQ(bytes[pair + 9], 3);  // ti: left-turn-follow
  double d[4];
  std::memcpy(d, bytes.data() + pair + 10, sizeof d);
  EXPECT_EQ(d[0], 1.25);  // d_min
  EXPECT_EQ(d[1], 7.5);   // rg
  EXPECT_EQ(d[2], 16.0);  // cd_distance
  EXPECT_EQ(d[3], -2.0);  // dm_change
  // The far pair: nothing valid, DM steady and TI weak as never computed.
  const size_t far = pair + 42;
  EXPECT_EQ(bytes[far + 4], 0);
  EXPECT_EQ(bytes[far + 7], 0);
  EXPECT_EQ(bytes[far + 8], kDmSteady);
  EXPECT_EQ(bytes[far + 9], static_cast<int>(Interaction::kWeak));
}

TEST(InteractionSectionTest, RejectsTruncatedAndMalformedBytes) {
  const std::string bytes = EncodeInteractionSection(Sample());
  InteractionSection out;
  std::string error;
  for (size_t n : {size_t{0}, size_t{3}, size_t{7}, bytes.size() - 1}) {
    EXPECT_FALSE(DecodeInteractionSection(bytes.substr(0, n), &out, &error)) << n;
  }
  EXPECT_FALSE(DecodeInteractionSection(bytes + "x", &out, &error));
  EXPECT_EQ(error, "interaction section: trailing bytes");
  std::string bad_version = bytes;
  bad_version[0] = 9;
  EXPECT_FALSE(DecodeInteractionSection(bad_version, &out, &error));
  EXPECT_EQ(error, "interaction section: version 9, expected 1");
  std::string bad_intent = bytes;
  bad_intent[1] = 7;
  EXPECT_FALSE(DecodeInteractionSection(bad_intent, &out, &error));
  std::string bad_ti = bytes;
  bad_ti[7 + 4 + 5] = 5;  // first pair's TI byte
  EXPECT_FALSE(DecodeInteractionSection(bad_ti, &out, &error));
  EXPECT_EQ(error, "interaction section: pair 0 out of range");
  std::string huge = bytes;
  huge[6] = 0x7f;  // pair count's high byte
  EXPECT_FALSE(DecodeInteractionSection(huge, &out, &error));
}

}  // namespace
}  // namespace ssli::interact
