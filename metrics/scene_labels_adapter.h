// Attaches the interaction labels of interact/ (SPEC §2 interacting set,
// SPEC §4 TI) to a SceneForecast, which itself carries only plain indices
// and flags. The one place metrics/ reads interact/scene_labels.h, and it
// uses only the kept flag, track index and TI label of each candidate.
//
//   ssli::interact::SceneLabels labels;
//   if (!ssli::interact::LabelScene(scene, map, ssli::interact::LabelOptions(), &labels, &error))
//   ... if (!ssli::metrics::AttachSceneLabels(scene, labels, &forecast, &error)) ...
//
// A kept pair whose TI label is missing (ti_valid false) counts as weak:
// strong-interactive needs a TI label that is not weak (SPEC §7).
#pragma once

#include <string>

#include "interact/scene_labels.h"
#include "io/scene.h"
#include "metrics/forecast.h"

namespace ssli::metrics {

// Sets labels_available, interactive, interacting and interacting_weak of
// *forecast (its agents matched to Scene::tracks by track id). False with
// "<scene>: <problem>" if the labels belong to another target, or a kept
// candidate has no agent (no prediction) in the forecast.
bool AttachSceneLabels(const io::Scene& scene, const interact::SceneLabels& labels,
                       SceneForecast* forecast, std::string* error);

}  // namespace ssli::metrics
