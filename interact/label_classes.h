// The class vocabularies of interaction labeling: target intent (SPEC §3)
// and the classification pretext labels CD, DM, TI (SPEC §4). The integer
// values are the class ids stored in caches and printed by
// `ssli label --dump_pairs`; never renumber them.
//
//   ssli::interact::Intent intent = ssli::interact::Intent::kLeftTurn;
//   std::cout << ssli::interact::IntentName(intent);              // "Left-turn"
//   ssli::interact::Intent parsed;
//   CHECK(ssli::interact::ParseIntent("Left-turn", &parsed));
#pragma once

#include <cstdint>
#include <string>

namespace ssli::interact {

enum class Intent : uint8_t {
  kStraight = 0,
  kLaneChange = 1,
  kRightTurn = 2,
  kLeftTurn = 3,
  kRightTurnWaiting = 4,
  kLeftTurnWaiting = 5,
  kOther = 6,
};
inline constexpr int kNumIntents = 7;
// "Straight", "Lane-change", "Right-turn", "Left-turn", "Right-turn-waiting",
// "Left-turn-waiting", "Other" (the dump's spelling).
const char* IntentName(Intent intent);
bool ParseIntent(const std::string& name, Intent* intent);
inline bool IsLeftTurn(Intent i) { return i == Intent::kLeftTurn || i == Intent::kLeftTurnWaiting; }
inline bool IsRightTurn(Intent i) {
  return i == Intent::kRightTurn || i == Intent::kRightTurnWaiting;
}

// CD: closest distance over common future steps, binned at 5 / 10 / 15 m.
inline constexpr int kNumCdClasses = 4;
const char* CdClassName(int cd);  // "<=5", "5-10", "10-15", ">15"

// DM: change of distance between the first and last common steps.
inline constexpr int kDmReceding = 0;
inline constexpr int kDmClosing = 1;
inline constexpr int kDmSteady = 2;
inline constexpr int kNumDmClasses = 3;
const char* DmClassName(int dm);  // "receding", "closing", "steady"

// TI: type of interaction of j relative to the target.
enum class Interaction : uint8_t {
  kCloseLead = 0,
  kCloseFollow = 1,
  kLeftTurnLead = 2,
  kLeftTurnFollow = 3,
  kWeak = 4,
};
inline constexpr int kNumInteractions = 5;
// "close-lead", "close-follow", "left-turn-lead", "left-turn-follow", "weak".
const char* InteractionName(Interaction ti);

}  // namespace ssli::interact
