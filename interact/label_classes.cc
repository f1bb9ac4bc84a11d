#include "interact/label_classes.h"

#include <glog/logging.h>

namespace ssli::interact {
namespace {

constexpr const char* kIntentNames[kNumIntents] = {
    "Straight",           "Lane-change",       "Right-turn", "Left-turn",
    "Right-turn-waiting", "Left-turn-waiting", "Other"};
constexpr const char* kCdNames[kNumCdClasses] = {"<=5", "5-10", "10-15", ">15"};
constexpr const char* kDmNames[kNumDmClasses] = {"receding", "closing", "steady"};
constexpr const char* kInteractionNames[kNumInteractions] = {
    "close-lead", "close-follow", "left-turn-lead", "left-turn-follow", "weak"};

}  // namespace

const char* IntentName(Intent intent) {
  const int i = static_cast<int>(intent);
  CHECK(i >= 0 && i < kNumIntents) << "bad intent " << i;
  return kIntentNames[i];
}

bool ParseIntent(const std::string& name, Intent* intent) {
  for (int i = 0; i < kNumIntents; ++i) {
    if (name == kIntentNames[i]) {
      *intent = static_cast<Intent>(i);
      return true;
    }
  }
  return false;
}

const char* CdClassName(int cd) {
  CHECK(cd >= 0 && cd < kNumCdClasses) << "bad CD class " << cd;
  return kCdNames[cd];
}

const char* DmClassName(int dm) {
  CHECK(dm >= 0 && dm < kNumDmClasses) << "bad DM class " << dm;
  return kDmNames[dm];
}

const char* InteractionName(Interaction ti) {
  const int i = static_cast<int>(ti);
  CHECK(i >= 0 && i < kNumInteractions) << "bad TI class " << i;
  return kInteractionNames[i];
}

}  // namespace ssli::interact
