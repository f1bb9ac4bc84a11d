// The three SUMO road networks the generated scenes come from, built with
// SUMO 1.15's netgenerate / netconvert (SUMO_NOTES.md settings):
//
//   grid      5x5 signalised grid, 200 m blocks, 2 lanes per direction, a
//             left-turn bay (1 lane, ~85 m) on every approach, 100 m fringe
//             streets. City "SUMO_GRID".
//   priority  a random network (fixed network seed) of priority junctions
//             with random 1-2 lane counts and priorities and left-turn bays
//             (~65 m). City "SUMO_PRIORITY".
//   arterial  the hand-written multi-lane arterial with ramps, merges and
//             lane drops (tools/arterial_network.h). City "SUMO_ARTERIAL".
//
// All use sidewalks and crossings (pedestrians), no turnarounds,
// --internal-junctions.vehicle-width 2.6 (wide left-turners waiting inside
// the junction clear the oncoming lanes) and --junctions.internal-link-detail
// 20 (smooth junction shapes); turn-bay jog links are removed
// (tools/turn_bay_jogs.h) so vehicles lane-change into bays. Bays are long
// because vehicles can only change into them after the widening: measured on
// 600 s grid runs, 45 m bays gave 133 emergency brakings, 85 m bays 29, and
// on the random network 436 vs 25 (35 m vs 65 m). The networks do
// not depend on the scene seed: every split of a data set shares the maps.
//
//   std::string net_path, error;
//   if (!ssli::tools::BuildSumoNetwork(ssli::tools::NetworkKind::kGrid, {}, work_dir, &net_path,
//   &error)) ...
#pragma once

#include <string>
#include <vector>

namespace ssli::tools {

enum class NetworkKind { kGrid = 0, kPriority = 1, kArterial = 2 };

const std::vector<NetworkKind>& AllNetworkKinds();
const char* NetworkKindName(NetworkKind kind);  // "grid", "priority", "arterial"
// CITY_NAME of its scenes and stem of its map file: "SUMO_GRID", ...
std::string NetworkCityName(NetworkKind kind);
bool ParseNetworkKind(const std::string& name, NetworkKind* kind);

struct NetworkOptions {
  int grid_junctions = 5;     // per side (grid)
  double grid_block = 200.0;  // m (grid)
  int priority_net_seed = 3;  // netgenerate --seed of the random network
  std::string sumo_home = "/usr/share/sumo";

  bool IsValid(std::string* error) const;
};

// Builds the network in `work_dir` (created if missing); *net_path is the
// final .net.xml. Commands and their output are logged to
// work_dir/commands.log.
bool BuildSumoNetwork(NetworkKind kind, const NetworkOptions& options, const std::string& work_dir,
                      std::string* net_path, std::string* error);

}  // namespace ssli::tools
