#include "interact/interaction_section.h"

#include <gtest/gtest.h>

namespace ssli {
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
  kept.labels.rg_valid = kept.labels.cd_valid = kept.labels.dm_valid = kept.labels.ti_valid = true;
  kept.labels.rg = 7.5;
  kept.labels.cd = 3;
  kept.labels.cd_distance = 16.0;
  kept.labels.dm = kDmClosing;
  kept.labels.dm_change = -2.0;
  kept.labels.ti = Interaction::kLeftTurnFollow;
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
}  // namespace ssli
