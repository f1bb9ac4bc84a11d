// Synthetic map-free scenes in which the target's future is, by
// construction, a function of another agent's observed state: the
// "can A2A learn interaction at all" probe (results/interaction/README.md).
//
// Each scene (in a target frame: target at the origin at step 19, heading +x;
// the whole scene is then rotated by a random heading and moved to a random
// origin, so the preprocessing's frame is exercised too):
//   - the target drives along +x at a constant speed v_T over the 20
//     observed steps, towards a conflict point (x_c, 0) it reaches at
//     t_T = x_c / v_T;
//   - a crossing agent drives along the line x = x_c (from y < 0 towards +y,
//     or from y > 0 towards -y) at a constant speed v_C and reaches the
//     conflict point at t_C; its whole 50-step track is constant-speed;
//   - if the crossing agent arrives first (t_C < t_T), the target brakes at a
//     constant deceleration from step 19 on and stops stop_margin metres
//     before the conflict point; otherwise it keeps its speed.
//   - distractors drive at constant speeds on parallel roads well away from
//     the target's path and decide nothing.
// |t_C - t_T| is drawn from [min_gap, max_gap] seconds, so the decision is
// never a coin toss. The target's own past is the same in both cases, so a
// predictor without agent-to-agent context (no-A2A) can only hedge its 6
// modes over the possible stopping points; one that reads the crossing
// agent's position and velocity can predict the future exactly.
//
//   CrossingSceneOptions options;
//   options.out_dir = "data/crossing/train";  options.scenes = 2000;  options.seed = 1;
//   CrossingSceneSummary summary;
//   if (!WriteCrossingScenes(options, &summary, &error)) LOG(FATAL) << error;
#pragma once

#include <cstdint>
#include <string>

#include "io/scene.h"

namespace ssli::tools {

struct CrossingSceneOptions {
  std::string out_dir;  // replaced whole by <n>.csv (n = 0..scenes-1); created if missing
  int scenes = 1000;    // >= 1
  uint64_t seed = 1;    // scene n is drawn from MixSeed(seed, n)
  double min_target_speed = 8.0, max_target_speed = 12.0;      // m/s
  double min_crossing_speed = 6.0, max_crossing_speed = 12.0;  // m/s
  double min_conflict_x = 15.0, max_conflict_x = 40.0;         // m ahead of the target
  double min_gap = 1.0, max_gap = 2.5;                         // |t_C - t_T|, seconds
  double stop_margin = 6.0;  // the target stops this far before x_c (m)
  double crossing_first_probability = 0.5;
  int distractors = 2;                  // constant-speed agents on parallel roads
  std::string city = "SYNTH_CROSSING";  // CITY_NAME (map-free)

  // False with the first invalid field: empty out_dir, scenes < 1, a range
  // whose min exceeds its max or is not positive, a stop point at or behind
  // the target (min_conflict_x <= stop_margin), a probability outside [0, 1],
  // distractors < 0, or a city name the CSV cannot hold.
  bool IsValid(std::string* error) const;
};

struct CrossingSceneSummary {
  int scenes_written = 0;
  int crossing_first = 0;  // scenes in which the target stops
  std::string Report() const;
};

// One scene, as WriteCrossingScenes writes it as `<index>.csv`.
// Precondition: options.IsValid().
io::Scene MakeCrossingScene(const CrossingSceneOptions& options, int index, bool* crossing_first);

// Writes options.scenes scenes (atomic per file, deterministic by seed).
// False with "<path>: <problem>" when a file cannot be written.
bool WriteCrossingScenes(const CrossingSceneOptions& options, CrossingSceneSummary* summary,
                         std::string* error);

}  // namespace ssli::tools
