// `ssli generate`: SUMO networks -> seeded simulations -> Argoverse v1.1
// scenes and vector maps (the project's embedded data; SPEC §1).
//
// Output layout (DIR = out_dir):
//   DIR/maps/<CITY>.xml         Argoverse vector map of each network, CITY in
//                               {SUMO_GRID, SUMO_PRIORITY, SUMO_ARTERIAL}
//   DIR/maps/<CITY>.lanes.csv   lane_id -> SUMO lane (and piece) mapping
//   DIR/<split>/<n>.csv         scenes 1..N, Argoverse columns; CITY_NAME is
//                               the map: DIR/maps/<CITY_NAME>.xml
//   DIR/<split>/<n>.classes     TRACK_ID,CLASS side file (io/argoverse_csv.h)
//   DIR/<split>/scenes.json     index: per scene its file, city, map path,
//                               network, SUMO run, start time, target SUMO id
//                               and interaction flags; plus the summary
//
// Scenes are split over the networks by `network_shares`; each network's
// share is made by runs of at most max_scenes_per_run scenes, each run a
// simulation with its own seed derived from (seed, network, run index),
// sized from the expected scene rate and topped up with further runs when
// rejections leave it short. Runs execute `jobs` at a time; their FCD files
// (~0.5 GB per 1000 scenes) are deleted as soon as they are converted. The
// output is a function of the options alone (not of `jobs` or timing):
// scene files are numbered in (network, run, window) order after all runs
// finish. Independent train/val/test sets come from different seeds.
//
//   ssli::tools::GenerateOptions options;
//   options.out_dir = "data/generated";
//   options.split = "train";
//   options.seed = 1;
//   options.scenes = 2000;
//   ssli::tools::GenerateSummary summary;
//   if (!ssli::tools::GenerateScenes(options, &summary, &error)) LOG(FATAL) << error;
//   std::cout << summary.FullReport();
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tools/driver_behaviour.h"
#include "tools/scene_cutter.h"
#include "tools/sumo_net_to_vector_map.h"
#include "tools/sumo_network.h"
#include "tools/sumo_run.h"

namespace ssli::tools {

struct GenerateOptions {
  std::string out_dir;
  std::string split = "train";  // subdirectory of out_dir
  std::vector<NetworkKind> networks = AllNetworkKinds();
  // Relative share of the scenes per network (missing kinds: 1).
  std::map<NetworkKind, double> network_shares = {
      {NetworkKind::kGrid, 0.4}, {NetworkKind::kPriority, 0.3}, {NetworkKind::kArterial, 0.3}};
  uint64_t seed = 1;
  int scenes = 100;             // total over the networks
  int jobs = 2;                 // simulations in parallel
  double noise = 0.0;           // m, Gaussian position noise (0.1-0.3 is realistic)
  bool overwrite = false;       // replace an existing non-empty split directory
  bool prune_maps = false;      // keep only lanes near the scenes (small fixtures)
  double prune_margin = 145.0;  // m around each target step-19 position (>= 100 sqrt 2:
                                // the SPEC §1 lane box in any target frame)
  bool keep_work = false;       // keep DIR/.work (logs, trips; FCD is always deleted)
  bool progress = true;         // progress line on stderr
  int max_scenes_per_run = 400;
  int max_rounds = 4;             // first round plus top-up rounds
  double warmup_seconds = 200.0;  // simulated time before the first window
  // Expected accepted scenes per simulated second, to size the first runs.
  std::map<NetworkKind, double> expected_scene_rate = {
      {NetworkKind::kGrid, 0.9}, {NetworkKind::kPriority, 0.8}, {NetworkKind::kArterial, 0.8}};
  std::string sumo_home;  // empty: $SUMO_HOME or /usr/share/sumo
  NetworkOptions network;
  SceneCutterOptions cutter;  // city, seed, max_scenes, noise set per run
  SumoNetConversionOptions map;
  // Demand per network; missing kinds use DefaultDemand.
  std::map<NetworkKind, DemandRates> demand;
  // Every class's departure rate times this (its period divided by it).
  double demand_scale = 1.0;
  // Motor-vehicle drivers' imperfection and reaction time (default: SUMO's).
  DriverBehaviour driver;

  bool IsValid(std::string* error) const;
};

struct GenerateRunReport {
  NetworkKind network = NetworkKind::kGrid;
  int index = 0;  // run index within its network
  uint64_t seed = 0;
  double simulated_seconds = 0.0;
  int quota = 0;
  int scenes = 0;
  int collisions = 0;  // collision records in the SUMO output
  int teleports = 0;   // teleport warnings
  double wall_seconds = 0.0;
};

struct GenerateSummary {
  int scenes_written = 0;
  std::map<std::string, int> scenes_per_city;
  SceneCutterStats cutter;  // merged over runs
  std::vector<GenerateRunReport> runs;
  double simulated_seconds = 0.0;
  double wall_seconds = 0.0;
  int64_t csv_bytes = 0;                 // scene CSVs only (not the .classes files)
  std::map<std::string, int> map_lanes;  // city -> lanes in the written map

  double ScenesPerSecond() const { return wall_seconds > 0 ? scenes_written / wall_seconds : 0.0; }
  std::string BriefReport() const;
  std::string FullReport() const;
};

bool GenerateScenes(const GenerateOptions& options, GenerateSummary* summary, std::string* error);

}  // namespace ssli::tools
