#include "io/map_catalog.h"

#include <algorithm>
#include <filesystem>
#include <string_view>
#include <vector>

#include "io/echo_text.h"

namespace ssli::io {
namespace {

constexpr std::string_view kReleasePrefix = "pruned_argoverse_";
constexpr std::string_view kReleaseSuffix = "_vector_map.xml";

// Whether `name` is pruned_argoverse_<city>_<id>_vector_map.xml with a
// non-empty all-digit <id>.
bool IsReleaseMapName(std::string_view name, const std::string& city) {
  const std::string head = std::string(kReleasePrefix) + city + "_";
  if (name.size() <= head.size() + kReleaseSuffix.size()) return false;
  if (name.substr(0, head.size()) != head) return false;
  if (name.substr(name.size() - kReleaseSuffix.size()) != kReleaseSuffix) return false;
  const std::string_view id =
      name.substr(head.size(), name.size() - head.size() - kReleaseSuffix.size());
  return std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

bool FindCityMapFile(const std::string& directory, const std::string& city, std::string* path,
                     std::string* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path plain = fs::path(directory) / (city + ".xml");
  if (!city.empty() && fs::is_regular_file(plain, ec)) {
    *path = plain.string();
    return true;
  }
  std::vector<std::string> release;
  if (!city.empty()) {
    for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (IsReleaseMapName(name, city) && it->is_regular_file(ec)) release.push_back(name);
    }
  }
  std::sort(release.begin(), release.end());
  if (release.size() == 1) {
    *path = (fs::path(directory) / release[0]).string();
    return true;
  }
  if (release.size() > 1) {
    std::string names;
    for (const std::string& n : release) names += (names.empty() ? "" : ", ") + n;
    *error = directory + ": several maps for city '" + city + "': " + names;
    return false;
  }
  *error = directory + ": no map for city '" + city + "' (looked for " + city + ".xml and " +
           std::string(kReleasePrefix) + city + "_<id>" + std::string(kReleaseSuffix) + ")";
  return false;
}

bool MapCatalog::Open(const std::string& file_or_dir, std::string* error) {
  root_ = file_or_dir;
  if (root_.empty()) return true;
  std::error_code ec;
  if (std::filesystem::is_directory(root_, ec)) {
    is_directory_ = true;
    return true;
  }
  if (!std::filesystem::is_regular_file(root_, ec)) {
    *error = root_ + ": no such map file or directory";
    return false;
  }
  const VectorMap* map;
  std::lock_guard<std::mutex> lock(mutex_);
  return Load("", "", &map, error);  // read the single map now: fail early
}

bool MapCatalog::ForCity(const std::string& city, const VectorMap** map, std::string* error) {
  *map = nullptr;
  if (root_.empty()) return true;
  const std::string key = is_directory_ ? city : std::string();
  // The city comes from a scene file and names a file in root_: it must not
  // reach outside it.
  if (is_directory_ && (city.empty() || city == "." || city == ".." ||
                        city.find_first_of(std::string_view("/\0", 2)) != std::string::npos)) {
    *error = root_ + ": CITY_NAME " + QuotedExcerpt(city) + " cannot name a map file";
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!Load(key, city, map, error)) return false;
  if (!is_directory_ && !(*map)->city.empty() && (*map)->city != city) {
    *error = root_ + ": this map is for city '" + (*map)->city + "', the scene's CITY_NAME is '" +
             city + "' (give --map a directory of per-city maps)";
    *map = nullptr;
    return false;
  }
  return true;
}

bool MapCatalog::Load(const std::string& key, const std::string& city, const VectorMap** map,
                      std::string* error) {
  if (auto it = maps_.find(key); it != maps_.end()) {
    *map = it->second.get();
    return true;
  }
  if (auto it = failures_.find(key); it != failures_.end()) {
    *error = it->second;
    return false;
  }
  std::string path = root_;
  std::string problem;
  if (is_directory_ && !FindCityMapFile(root_, city, &path, &problem)) {
    failures_[key] = *error = problem;
    return false;
  }
  auto loaded = std::make_unique<VectorMap>();
  if (!ReadVectorMapXml(path, loaded.get(), &problem)) {
    failures_[key] = *error = problem;
    return false;
  }
  loaded->BuildIndex();
  *map = loaded.get();
  maps_[key] = std::move(loaded);
  return true;
}

}  // namespace ssli::io
