#include "interact/pair_table.h"

#include <cstdio>

#include <glog/logging.h>

namespace ssli::interact {
namespace {

void AppendFixed4(double v, std::string* out) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.4f", v);
  out->append(buffer);
}

}  // namespace

std::string PairTableHeader() {
  return "scene,target,other,d_min,oncoming,kept,intent,rg,cd,dm,ti\n";
}

void AppendPairRows(const io::Scene& scene, const SceneLabels& labels, std::string* out) {
  CHECK_EQ(labels.target_index, scene.target_index) << "labels of another scene";
  const std::string& target_id = scene.target().id;
  for (const CandidateLabel& c : labels.candidates) {
    CHECK(c.track_index >= 0 && c.track_index < static_cast<int>(scene.tracks.size()));
    const PretextLabels& l = c.labels;
    out->append(scene.name).append(",").append(target_id).append(",");
    out->append(scene.tracks[c.track_index].id).append(",");
    if (c.d_min_exact) AppendFixed4(c.d_min, out);
    out->append(c.oncoming ? ",1" : ",0").append(c.kept ? ",1," : ",0,");
    out->append(IntentName(labels.intent)).append(",");
    if (l[PretextTask::kRangeGap].valid) AppendFixed4(l[PretextTask::kRangeGap].value, out);
    out->append(",");
    if (l[PretextTask::kClosestDistance].valid)
      out->append(std::to_string(l[PretextTask::kClosestDistance].class_id()));
    out->append(",");
    if (l[PretextTask::kDirectionOfMovement].valid)
      out->append(std::to_string(l[PretextTask::kDirectionOfMovement].class_id()));
    out->append(",");
    if (l[PretextTask::kTypeOfInteraction].valid)
      out->append(std::to_string(l[PretextTask::kTypeOfInteraction].class_id()));
    out->append("\n");
  }
}

}  // namespace ssli::interact
