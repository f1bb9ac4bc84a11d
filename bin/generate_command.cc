// ssli generate: SUMO simulations -> Argoverse-format scenes + vector maps.
//
//   ssli generate --out=data/generated --network=all --seed=1 --scenes=2000 --split=train
//
// writes DIR/<split>/<n>.csv (+ .classes, scenes.json) and DIR/maps/<CITY>.xml;
// a scene's CITY_NAME names its map. See tools/scene_generator.h.
//
//   ssli generate --synthetic=crossing --out=data/crossing --split=train --scenes=2000 --seed=1
//
// writes map-free synthetic scenes instead, in which a crossing agent
// decides whether the target stops (tools/crossing_scenes.h).
#include <iostream>
#include <sstream>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "tools/crossing_scenes.h"
#include "tools/scene_generator.h"

DEFINE_string(network, "all", "grid, priority, arterial, all, or a comma-separated list");
DEFINE_int32(scenes, 100, "scenes to write (split over the networks)");
DEFINE_string(split, "train", "output subdirectory (train, val, test; use different --seed each)");
DEFINE_double(noise, 0.0, "sigma (m) of Gaussian noise added to positions; 0.1-0.3 is realistic");
DEFINE_bool(prune_maps, false, "keep only map lanes near the written scenes (small fixtures)");
DEFINE_bool(keep_work, false, "keep <out>/.work (SUMO inputs and logs; FCD is always deleted)");
DEFINE_bool(progress, true, "progress line on stderr");
DEFINE_int32(grid_junctions, 5, "junctions per side of the grid network");
DEFINE_double(sim_warmup, 200.0, "simulated seconds before the first scene window");
DEFINE_string(synthetic, "",
              "crossing: map-free synthetic scenes where a crossing agent decides whether the "
              "target stops (no SUMO; writes <out>/<split>/<n>.csv)");
DEFINE_int32(max_scenes_per_run, 400, "scenes per SUMO run at most (more runs, more parallelism)");
DEFINE_double(demand_scale, 1.0,
              "multiplies every road-user class's departure rate (2 = twice the traffic)");
DEFINE_double(held_target_weight, 0.0,
              "extra draw weight of target candidates held by others (braked or stopped behind "
              "a road user in their path; docs/design.md section 9)");
DEFINE_double(left_turn_target_weight, 12.0, "extra draw weight of left-turning target candidates");
DEFINE_double(lane_change_target_weight, 5.0,
              "extra draw weight of lane-changing target candidates");
DEFINE_double(driver_imperfection, -1.0,
              "SUMO driver imperfection (Krauss sigma, 0-1) of cars, trucks and buses; negative: "
              "SUMO's default 0.5 (docs/design.md section 9)");
DEFINE_double(reaction_time, 0.0,
              "seconds between a motor-vehicle driver's decisions (SUMO actionStepLength, whole "
              "seconds); 0: every step");

namespace ssli {
namespace {

bool ParseNetworks(const std::string& text, std::vector<tools::NetworkKind>* kinds) {
  kinds->clear();
  if (text == "all") {
    *kinds = tools::AllNetworkKinds();
    return true;
  }
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    tools::NetworkKind kind;
    if (!tools::ParseNetworkKind(name, &kind)) return false;
    kinds->push_back(kind);
  }
  return !kinds->empty();
}

int RunCrossingScenes() {
  tools::CrossingSceneOptions options;
  options.out_dir = FLAGS_out + "/" + FLAGS_split;
  options.scenes = FLAGS_scenes;
  options.seed = static_cast<uint64_t>(FLAGS_seed);
  tools::CrossingSceneSummary summary;
  std::string error;
  if (!tools::WriteCrossingScenes(options, &summary, &error)) {
    std::cerr << "ssli generate: " << error << "\n";
    return 1;
  }
  std::cout << summary.Report();
  return 0;
}

int RunGenerate(const std::vector<std::string>&) {
  tools::GenerateOptions options;
  options.out_dir = FLAGS_out;
  if (!ParseNetworks(FLAGS_network, &options.networks)) {
    std::cerr << "ssli generate: --network must be grid, priority, arterial, all or a list\n";
    return 2;
  }
  if (FLAGS_seed < 0) {
    std::cerr << "ssli generate: --seed must be >= 0\n";
    return 2;
  }
  if (!FLAGS_synthetic.empty()) {
    if (FLAGS_synthetic != "crossing") {
      std::cerr << "ssli generate: --synthetic must be crossing\n";
      return 2;
    }
    return RunCrossingScenes();
  }
  options.seed = static_cast<uint64_t>(FLAGS_seed);
  options.scenes = FLAGS_scenes;
  options.split = FLAGS_split;
  options.jobs = FLAGS_threads;
  options.noise = FLAGS_noise;
  options.overwrite = FLAGS_overwrite;
  options.prune_maps = FLAGS_prune_maps;
  options.keep_work = FLAGS_keep_work;
  options.progress = FLAGS_progress;
  options.network.grid_junctions = FLAGS_grid_junctions;
  options.warmup_seconds = FLAGS_sim_warmup;
  options.max_scenes_per_run = FLAGS_max_scenes_per_run;
  options.demand_scale = FLAGS_demand_scale;
  options.cutter.held_weight = FLAGS_held_target_weight;
  options.cutter.left_turn_weight = FLAGS_left_turn_target_weight;
  options.cutter.lane_change_weight = FLAGS_lane_change_target_weight;
  options.driver.imperfection = FLAGS_driver_imperfection;
  options.driver.reaction_time = FLAGS_reaction_time;
  tools::GenerateSummary summary;
  std::string error;
  if (!tools::GenerateScenes(options, &summary, &error)) {
    std::cerr << "ssli generate: " << error << "\n";
    return 1;
  }
  std::cout << summary.FullReport();
  return 0;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(generate, "make Argoverse-format scenes and maps with SUMO",
                      "out,seed,threads,overwrite", ssli::RunGenerate);
