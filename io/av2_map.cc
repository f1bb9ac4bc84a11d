#include "io/av2_map.h"

#include <algorithm>
#include <filesystem>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/csv_text.h"

namespace ssli::io {
namespace {

// An optional lane id: null or an integer.
bool OptionalId(const nlohmann::json& j, const char* key, std::optional<int64_t>* id) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return true;
  if (!it->is_number_integer()) return false;
  *id = it->get<int64_t>();
  return true;
}

bool IdList(const nlohmann::json& j, const char* key, std::vector<int64_t>* ids) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return true;
  if (!it->is_array()) return false;
  for (const auto& v : *it) {
    if (!v.is_number_integer()) return false;
    ids->push_back(v.get<int64_t>());
  }
  return true;
}

}  // namespace

std::string Av2MapPathForScenario(const std::string& scenario_path) {
  const std::filesystem::path p(scenario_path);
  const std::string name = p.filename().string();
  constexpr std::string_view kPrefix = "scenario_", kSuffix = ".parquet";
  if (name.size() <= kPrefix.size() + kSuffix.size() || name.rfind(kPrefix, 0) != 0 ||
      name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0)
    return "";
  const std::string id = name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
  return (p.parent_path() / ("log_map_archive_" + id + ".json")).string();
}

bool ReadAv2MapJson(const std::string& path, VectorMap* map, std::string* error) {
  std::string text;
  if (!ReadTextFile(path, &text, error)) return false;
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  auto fail = [&](const std::string& problem) {
    *error = path + ": " + problem;
    return false;
  };
  if (j.is_discarded()) return fail("not valid JSON");
  const auto segments = j.find("lane_segments");
  if (!j.is_object() || segments == j.end() || !segments->is_object())
    return fail("no \"lane_segments\" object (not an Argoverse 2 log map archive)");
  std::vector<Lane> lanes;
  std::unordered_set<int64_t> ids;
  for (const auto& [key, seg] : segments->items()) {
    const std::string where = "lane segment " + key + ": ";
    if (!seg.is_object() || !seg.contains("id") || !seg["id"].is_number_integer())
      return fail(where + "no integer \"id\"");
    Lane lane;
    lane.id = seg["id"].get<int64_t>();
    if (!ids.insert(lane.id).second) return fail(where + "repeated id " + std::to_string(lane.id));
    const auto centerline = seg.find("centerline");
    if (centerline == seg.end() || !centerline->is_array() || centerline->size() < 2)
      return fail(where + "\"centerline\" missing or with fewer than 2 points");
    for (const auto& point : *centerline) {
      if (!point.is_object() || !point.contains("x") || !point.contains("y") ||
          !point["x"].is_number() || !point["y"].is_number())
        return fail(where + "centerline point without numeric x and y");
      lane.centerline.emplace_back(point["x"].get<double>(), point["y"].get<double>());
    }
    if (const auto it = seg.find("is_intersection"); it != seg.end()) {
      if (!it->is_boolean()) return fail(where + "\"is_intersection\" is not true/false");
      lane.is_intersection = it->get<bool>();
    }
    if (!OptionalId(seg, "left_neighbor_id", &lane.l_neighbor_id) ||
        !OptionalId(seg, "right_neighbor_id", &lane.r_neighbor_id) ||
        !IdList(seg, "predecessors", &lane.predecessors) ||
        !IdList(seg, "successors", &lane.successors))
      return fail(where + "a neighbour, predecessor or successor id is not an integer");
    lanes.push_back(std::move(lane));
  }
  // Links out of the archive's crop are dropped.
  auto known = [&](int64_t id) { return ids.count(id) > 0; };
  VectorMap out;
  for (Lane& lane : lanes) {
    if (lane.l_neighbor_id && !known(*lane.l_neighbor_id)) lane.l_neighbor_id.reset();
    if (lane.r_neighbor_id && !known(*lane.r_neighbor_id)) lane.r_neighbor_id.reset();
    auto drop_unknown = [&](std::vector<int64_t>* v) {
      v->erase(std::remove_if(v->begin(), v->end(), [&](int64_t id) { return !known(id); }),
               v->end());
    };
    drop_unknown(&lane.predecessors);
    drop_unknown(&lane.successors);
    out.AddLane(std::move(lane));
  }
  *map = std::move(out);
  return true;
}

}  // namespace ssli::io
