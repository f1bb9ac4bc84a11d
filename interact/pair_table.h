// The candidate table of `ssli label --dump_pairs` (SPEC §2-§4): one CSV row per
// SPEC §2 candidate, columns exactly
//   scene,target,other,d_min,oncoming,kept,intent,rg,cd,dm,ti
// scene = file stem, target/other = TRACK_IDs, d_min in metres with 4
// decimals, oncoming/kept 0/1, intent by IntentName, rg (4 decimals) wherever
// both agents exist at future step 20 (else empty), cd/dm/ti class ids for
// kept pairs only (else empty). A d_min that is only a lower bound
// (CandidateLabel::d_min_exact false) is printed empty: label with
// LabelOptions::exact_far_distances for a complete table.
//
//   std::string csv = ssli::interact::PairTableHeader();
//   ssli::interact::AppendPairRows(scene, labels, &csv);
#pragma once

#include <string>

#include "interact/scene_labels.h"
#include "io/scene.h"

namespace ssli::interact {

// "scene,target,other,d_min,oncoming,kept,intent,rg,cd,dm,ti\n"
std::string PairTableHeader();

// Appends one line per labels.candidates entry, in candidate order.
// `labels` must come from labeling `scene`.
void AppendPairRows(const io::Scene& scene, const SceneLabels& labels, std::string* out);

}  // namespace ssli::interact
