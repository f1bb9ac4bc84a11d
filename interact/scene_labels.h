// Interaction curation and pretext pseudo-labels of one scene: SPEC §2
// (paper Algorithm 1) for the target T, §3 intent, §4 labels.
//
// Candidates: every other track kept by §1 (observed at step 19, inside
// [-100, 100]^2 of the target frame) with >= 10 valid future steps. For
// each: d_Tj (closest approach of the raw futures, FCL broad-phase + exact
// test), the oncoming test, kept / dropped, and labels. The interacting set
// A_T = kept candidates; the scene is interactive iff A_T is non-empty.
//
//   ssli::interact::LabelOptions options;
//   ssli::interact::SceneLabels labels;
//   std::string error;
//   if (!ssli::interact::LabelScene(scene, map_or_null, options, &labels, &error)) skip(error);
//   for (const ssli::interact::CandidateLabel& c : labels.candidates)
//     if (c.kept) train_on(c.track_index, c.labels);
//
// Only the target and those candidates with d_Tj < d_th whose heading or
// bridged position a rule actually consults are smoothed (closing is tested
// before the heading; TI's lane relation only when it can change the class). A null map (or a map
// without lanes near the agents) selects the map-free rules. Thread-safe for distinct outputs once
// map->BuildIndex() has been called.
#pragma once

#include <string>
#include <vector>

#include "interact/intent.h"
#include "interact/label_classes.h"
#include "interact/label_options.h"
#include "interact/pretext_labels.h"
#include "io/scene.h"
#include "io/scene_tensors.h"
#include "io/track_smoother.h"
#include "io/vector_map.h"

namespace ssli::interact {

struct CandidateLabel {
  int track_index = -1;  // into Scene::tracks
  // d_Tj (SPEC §2 step 1), metres. Exact when d_min_exact; otherwise (far
  // candidates, LabelOptions::exact_far_distances false) a lower bound that
  // is >= d_th.
  double d_min = 0.0;
  bool d_min_exact = false;
  int t1 = 0, t2 = 0;     // future steps attaining d_min (exact only), SPEC §4 ties
  int smoothed = -1;      // index into SceneLabels::smoothed, -1 if not needed
  bool oncoming = false;  // SPEC §2 step 3 (only tested when d_min < d_th)
  bool kept = false;      // in A_T
  // RG wherever both exist at future step 20 (every candidate); CD, DM, TI
  // only for kept candidates (their *_valid is false otherwise).
  PretextLabels labels;
};

// Seconds per stage, filled when LabelOptions::profile is set.
struct LabelProfile {
  double frame = 0.0;        // target frame (a Ceres solve in robust mode)
  double smoothing = 0.0;    // whole-track Ceres smoothing (target + candidates)
  double candidates = 0.0;   // SPEC §2 candidate selection, future extraction
  double broad_phase = 0.0;  // FCL tree build and query
  double distances = 0.0;    // exact closest approaches
  double intent = 0.0;       // SPEC §3 including lane matching
  double pairs = 0.0;        // oncoming tests, lane relations, pretext labels
};

struct SceneLabels {
  std::string scene_name;
  int target_index = -1;
  io::TargetFrame frame;
  Intent intent = Intent::kOther;
  IntentEvidence intent_evidence;
  // Whole-track smoothings used: smoothed[0] is the target's;
  // smoothed_track[k] is the Scene::tracks index of smoothed[k].
  std::vector<io::SmoothedTrack> smoothed;
  std::vector<int> smoothed_track;
  std::vector<CandidateLabel> candidates;  // increasing track_index
  int num_kept = 0;
  int num_dropped_oncoming = 0;
  bool interactive = false;  // num_kept >= 1
  LabelProfile profile;
};

// Computes the target frame (options.frame_mode) and labels the scene.
// False with "<scene>: <problem>" if the target is missing at step 19, the
// options are invalid, or the smoother fails.
bool LabelScene(const io::Scene& scene, const io::VectorMap* map, const LabelOptions& options,
                SceneLabels* labels, std::string* error);

// The same with a target frame already computed (e.g. by PreprocessScene,
// saving its Ceres solve); frame_mode is then ignored.
bool LabelSceneInFrame(const io::Scene& scene, const io::VectorMap* map,
                       const io::TargetFrame& frame, const LabelOptions& options,
                       SceneLabels* labels, std::string* error);

}  // namespace ssli::interact
