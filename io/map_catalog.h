// Which vector map belongs to a scene. `--map` names either one XML file
// (used for every scene) or a directory holding "<CITY_NAME>.xml" files (the
// SUMO generator writes CITY_NAME = map name, e.g. SUMO_GRID). Maps are read
// once, on first use, and shared read-only between threads.
//
//   ssli::MapCatalog maps;
//   if (!maps.Open(flag_map, &error)) ...       // "" = map-free
//   const ssli::VectorMap* map;                 // null for map-free scenes
//   if (!maps.ForCity(scene.city, &map, &error)) skip("no_map_for_city");
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "io/vector_map.h"

namespace ssli {

class MapCatalog {
 public:
  // `file_or_dir` empty: every scene is map-free.
  bool Open(const std::string& file_or_dir, std::string* error);
  bool has_maps() const { return !root_.empty(); }
  // Sets *map (null when map-free). False if the city's map is missing or bad.
  bool ForCity(const std::string& city, const VectorMap** map, std::string* error);

 private:
  std::string root_;
  bool is_directory_ = false;
  std::mutex mutex_;
  std::unordered_map<std::string, std::unique_ptr<VectorMap>> maps_;
  std::unordered_map<std::string, std::string> failures_;
};

}  // namespace ssli
