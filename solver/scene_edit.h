// Edited copies of a cached scene's tensors for probing a trained network:
// actor rows copied between scenes, or taken out. Everything else of the
// scene (name, city, target frame, lane graph) is kept; a cached scene's
// extra sections (e.g. interaction labels, whose actor indices would no
// longer match) are not part of SceneTensors and so are not carried over.
//
//   // The scene as the network sees it with agents 3 and 5 gone: their A2A
//   // connections to the target (and to everyone else) are cut.
//   SceneTensors cut = WithoutActors(cached.tensors, {3, 5});
#pragma once

#include <set>
#include <string>

#include "io/scene_tensors.h"

namespace ssli::solver {

// Copies actor row `r` of `from` into row `at` of `to` (whose actor
// matrices the caller has sized to hold it); the track id gets `id_prefix`.
void CopyActorRow(const io::SceneTensors& from, int r, io::SceneTensors* to, int at,
                  const std::string& id_prefix = "");

// A scene with `scene`'s name, city, frame and lane graph and `num_actors`
// actor rows to fill (CopyActorRow).
io::SceneTensors WithActorRows(const io::SceneTensors& scene, int num_actors);

// `scene` without the actor rows in `rows` (row 0, the target, is always
// kept; rows out of range are ignored), the others in their order.
io::SceneTensors WithoutActors(const io::SceneTensors& scene, const std::set<int>& rows);

}  // namespace ssli::solver
