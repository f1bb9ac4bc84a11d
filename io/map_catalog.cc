#include "io/map_catalog.h"

#include <filesystem>

#include "io/echo_text.h"

namespace ssli {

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
  return ForCity("", &map, error);  // read the single map now: fail early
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
  if (auto it = maps_.find(key); it != maps_.end()) {
    *map = it->second.get();
    return true;
  }
  if (auto it = failures_.find(key); it != failures_.end()) {
    *error = it->second;
    return false;
  }
  const std::string path = is_directory_ ? root_ + "/" + city + ".xml" : root_;
  auto loaded = std::make_unique<VectorMap>();
  std::string read_error;
  if (!ReadVectorMapXml(path, loaded.get(), &read_error)) {
    failures_[key] = *error = read_error;
    return false;
  }
  loaded->BuildIndex();
  *map = loaded.get();
  maps_[key] = std::move(loaded);
  return true;
}

}  // namespace ssli
