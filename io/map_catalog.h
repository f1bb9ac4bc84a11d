// Which vector map belongs to a scene (SPEC §1). `--map` names either one
// XML file or a directory of maps. Maps are read once, on first use, and
// shared read-only between threads.
//
// A directory holds, per CITY_NAME, either "<CITY_NAME>.xml" (the SUMO
// generator writes CITY_NAME = map name, e.g. SUMO_GRID) or the Argoverse v1
// release name "pruned_argoverse_<CITY_NAME>_<id>_vector_map.xml" (e.g.
// pruned_argoverse_MIA_10316_vector_map.xml); the release's .npy/.json side
// files beside them are not read. "<CITY_NAME>.xml" wins when both exist.
//
// A single file is used for every scene whose city it matches: its city is
// the root's city="..." attribute or comes from an Argoverse release name
// (VectorMap::city). A map with a city refuses scenes of another city
// (ForCity is false with both names, so the scene is skipped and counted);
// a map without one (a plain <ArgoverseVectorMap> under another name) is
// applied to every scene.
//
//   ssli::io::MapCatalog maps;
//   if (!maps.Open(flag_map, &error)) ...       // "" = map-free
//   const ssli::io::VectorMap* map;                 // null for map-free scenes
//   if (!maps.ForCity(scene.city, &map, &error)) skip("no_map_for_city");
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "io/vector_map.h"

namespace ssli::io {

class MapCatalog {
 public:
  // `file_or_dir` empty: every scene is map-free.
  bool Open(const std::string& file_or_dir, std::string* error);
  bool has_maps() const { return !root_.empty(); }
  // Sets *map (null when map-free). False if the city's map is missing or
  // bad, or (single file) the map belongs to another city.
  bool ForCity(const std::string& city, const VectorMap** map, std::string* error);

 private:
  bool Load(const std::string& key, const std::string& city, const VectorMap** map,
            std::string* error);

  std::string root_;
  bool is_directory_ = false;
  std::mutex mutex_;
  std::unordered_map<std::string, std::unique_ptr<VectorMap>> maps_;
  std::unordered_map<std::string, std::string> failures_;
};

// The map file of `city` in `directory` by the naming rules above; false
// with a message naming the directory, the city and the names tried (or the
// competing release files when more than one matches).
bool FindCityMapFile(const std::string& directory, const std::string& city, std::string* path,
                     std::string* error);

}  // namespace ssli::io
