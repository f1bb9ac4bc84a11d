// Interaction labels as stored in the dataset cache: the bytes of section
// kSectionInteractionLabels (io/dataset_cache.h) of a CachedScene. Pairs
// refer to actor rows of the cached SceneTensors (row 0 = target), so
// training reads A_T and the pretext labels without the raw scene.
//
//   // In a SceneProcessor (io/cache_builder.h), after preprocessing:
//   ssli::interact::SceneLabels labels;
//   ssli::interact::LabelSceneInFrame(scene, map, cached->tensors.frame, options, &labels, &error);
//   ssli::interact::InteractionSection section;
//   ssli::interact::MakeInteractionSection(scene, labels, cached->tensors, &section, &error);
//   cached->sections[ssli::io::kSectionInteractionLabels] =
//   ssli::interact::EncodeInteractionSection(section);
//
//   // When training:
//   ssli::interact::InteractionSection s;
//   if (!ssli::interact::DecodeInteractionSection(cached.sections.at(kSectionInteractionLabels),
//   &s, &error)) for (const ssli::interact::InteractionPair& p : s.pairs) if (p.kept) use(p.actor,
//   p.labels);
//
// Encoding: little-endian, a version byte first; decoding checks sizes and
// ranges and reports a truncated or malformed section.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "interact/label_classes.h"
#include "interact/pretext_labels.h"
#include "interact/scene_labels.h"
#include "io/scene.h"
#include "io/scene_tensors.h"

namespace ssli::interact {

inline constexpr uint8_t kInteractionSectionVersion = 1;

struct InteractionPair {
  int32_t actor = -1;  // SceneTensors row of j
  double d_min = 0.0;  // CandidateLabel::d_min (a lower bound unless d_min_exact)
  bool d_min_exact = false;
  uint8_t t1 = 0, t2 = 0;  // future steps attaining d_min
  bool oncoming = false;
  bool kept = false;     // j is in A_T
  PretextLabels labels;  // RG for all, CD / DM / TI valid for kept pairs only

  bool operator==(const InteractionPair&) const;
};

struct InteractionSection {
  Intent intent = Intent::kOther;
  bool interactive = false;
  std::vector<InteractionPair> pairs;  // every SPEC §2 candidate, increasing actor row

  bool operator==(const InteractionSection&) const = default;
};

// Maps each candidate's track to its actor row by TRACK_ID. False if a
// candidate is not an actor of `tensors` (labels and tensors disagree on the
// frame or the actor rule), or the target is not row 0.
bool MakeInteractionSection(const io::Scene& scene, const SceneLabels& labels,
                            const io::SceneTensors& tensors, InteractionSection* section,
                            std::string* error);

std::string EncodeInteractionSection(const InteractionSection& section);
bool DecodeInteractionSection(std::string_view bytes, InteractionSection* section,
                              std::string* error);

}  // namespace ssli::interact
