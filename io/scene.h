// A raw forecasting scene as read from an Argoverse v1.1 CSV (SPEC §1).
//
// A scene is exactly kSceneSteps = 50 steps: steps 0..19 observed (19 is
// "now"), 20..49 the future. Step indices are the ranks of the distinct
// timestamps of the file, never t * 0.1 (real Argoverse steps are uneven).
// Every track stores all 50 slots; `valid[s]` says whether the file has a row
// for that track at step s (late, early, gappy and one-row tracks are normal).
// An observation-only scene (the Argoverse v1 test split: 20 timestamps, no
// future) has steps 0..19 only: no track is valid at 20..49 and those
// timestamps are 0.
//
//   ssli::io::Scene scene;
//   std::string error;
//   if (!ssli::io::ReadArgoverseCsv("2645.csv", &scene, &error)) LOG(ERROR) << error;
//   const ssli::io::Track& target = scene.tracks[scene.target_index];
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ssli::io {

inline constexpr int kSceneSteps = 50;
inline constexpr int kObservedSteps = 20;  // steps 0..19
inline constexpr int kNowStep = 19;        // t = 0
inline constexpr int kFutureSteps = 30;    // T_c; future step k = step 19 + k

// The OBJECT_TYPE column of Argoverse v1.1.
enum class ObjectType : uint8_t { kAv = 0, kAgent = 1, kOthers = 2 };

// What the road user is. Argoverse v1.1 CSVs do not carry it (kUnknown, read
// as a vehicle); SUMO-made scenes keep it in a side file (see
// io/argoverse_csv.h) so per-class metrics are possible.
enum class AgentClass : uint8_t {
  kUnknown = 0,
  kCar = 1,
  kTruck = 2,
  kBus = 3,
  kBicycle = 4,
  kPedestrian = 5,
};

const char* ObjectTypeName(ObjectType type);  // "AV", "AGENT", "OTHERS"
const char* AgentClassName(AgentClass cls);   // "unknown", "car", ...
// Parses a name produced by AgentClassName; false if unknown.
bool ParseAgentClass(const std::string& name, AgentClass* cls);

struct Track {
  std::string id;  // TRACK_ID as in the file
  ObjectType type = ObjectType::kOthers;
  AgentClass agent_class = AgentClass::kUnknown;
  std::array<Eigen::Vector2d, kSceneSteps> xy;  // city coordinates, metres
  std::array<bool, kSceneSteps> valid{};        // row present at this step

  Track() { xy.fill(Eigen::Vector2d::Zero()); }
  int NumValid() const;
  int FirstValid() const;  // -1 if none
  int LastValid() const;   // -1 if none
};

struct Scene {
  std::string name;                              // file stem, e.g. "2645"
  std::string city;                              // CITY_NAME, e.g. "MIA"
  std::array<double, kSceneSteps> timestamps{};  // seconds, strictly increasing
  std::vector<Track> tracks;                     // file order of first appearance
  int target_index = -1;                         // the AGENT track
  int av_index = -1;                             // the AV track, -1 if absent
  bool observation_only = false;                 // kObservedSteps steps, no future

  int num_steps() const { return observation_only ? kObservedSteps : kSceneSteps; }

  const Track& target() const { return tracks[target_index]; }
};

}  // namespace ssli::io
