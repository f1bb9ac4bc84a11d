// Random scenes with the shape of preprocessed LaneGCN inputs (SPEC §1), for
// the nets tests and benchmarks: a road network of straight multi-lane roads
// through a square box (centerlines cut into ~16 m lanes of 2 m segments,
// successor links along lanes and a few branching links between nearby lane
// ends, pre/suc dilated by walks as in io/lane_graph.h, left/right links to
// the neighbouring same-direction lane), and actors driving along lanes with
// 20 observed steps (some with a shorter observed run) and 30 future steps
// (some with missing future steps). Everything is in the frame of actor 0,
// which sits at the origin heading +x.
//
//   SyntheticSceneOptions options;              // ~15 actors, ~600 lane nodes
//   SceneTensors a = MakeSyntheticScene(options, /*seed=*/1);
//   SceneBatch batch = CollateScenes({&a, &b});
#pragma once

#include <cstdint>

#include "io/scene_tensors.h"

namespace ssli::nets {

struct SyntheticSceneOptions {
  int actors = 15;              // >= 1
  int lane_nodes = 600;         // roads are added until the graph has at least this many nodes
  double box = 100.0;           // the network lies in [-box, box]^2 (before re-centring on actor 0)
  double segment_length = 2.0;  // metres per lane node
  int nodes_per_lane = 8;       // lane length in segments
  double branch_probability = 0.3;  // extra successor link from a lane end to a nearby lane start
  double partial_past_probability = 0.2;    // actor observed only from a random later step
  double partial_future_probability = 0.2;  // actor with its last future steps missing
};

io::SceneTensors MakeSyntheticScene(const SyntheticSceneOptions& options, uint64_t seed);

}  // namespace ssli::nets
