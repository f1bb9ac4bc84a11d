#include "solver/scene_edit.h"

#include <vector>

namespace ssli::solver {

void CopyActorRow(const io::SceneTensors& from, int r, io::SceneTensors* to, int at,
                  const std::string& id_prefix) {
  to->track_id[at] = id_prefix + from.track_id[r];
  to->agent_class[at] = from.agent_class[r];
  to->object_type[at] = from.object_type[r];
  to->past.row(at) = from.past.row(r);
  to->ctrs.row(at) = from.ctrs.row(r);
  to->future.row(at) = from.future.row(r);
  to->future_valid.row(at) = from.future_valid.row(r);
}

io::SceneTensors WithActorRows(const io::SceneTensors& scene, int num_actors) {
  io::SceneTensors edited;
  edited.name = scene.name;
  edited.city = scene.city;
  edited.frame = scene.frame;
  edited.graph = scene.graph;
  edited.track_id.resize(num_actors);
  edited.agent_class.resize(num_actors);
  edited.object_type.resize(num_actors);
  edited.past.resize(num_actors, scene.past.cols());
  edited.ctrs.resize(num_actors, scene.ctrs.cols());
  edited.future.resize(num_actors, scene.future.cols());
  edited.future_valid.resize(num_actors, scene.future_valid.cols());
  return edited;
}

io::SceneTensors WithoutActors(const io::SceneTensors& scene, const std::set<int>& rows) {
  std::vector<int> kept;
  for (int r = 0; r < scene.num_actors(); ++r)
    if (r == 0 || !rows.count(r)) kept.push_back(r);
  const int n = static_cast<int>(kept.size());
  io::SceneTensors edited = WithActorRows(scene, n);
  for (int i = 0; i < n; ++i) CopyActorRow(scene, kept[i], &edited, i);
  return edited;
}

}  // namespace ssli::solver
