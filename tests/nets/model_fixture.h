// Small networks and synthetic batches for the nets model tests.
#pragma once

#include <memory>
#include <vector>

#include "io/scene_tensors.h"
#include "nets/net_config.h"
#include "nets/ssli_net.h"
#include "nets/synthetic_scene.h"

namespace ssli::nets::test {

// The SPEC §5 architecture at small widths: every layer kind, few parameters.
inline NetConfig SmallConfig() {
  NetConfig c;
  c.actor_channels = {4, 6, 8};
  c.actor_width = 8;
  c.map_width = 6;
  c.pretext_width = 5;
  c.pretext = {true, true, true, true};
  return c;
}

// Scenes that own their tensors, plus their batch.
struct TestBatch {
  std::vector<std::unique_ptr<io::SceneTensors>> scenes;
  io::SceneBatch batch;
  std::vector<ActorPair> pairs;  // (target, j) for every other actor of each scene

  void Add(const io::SceneTensors& scene) {
    scenes.push_back(std::make_unique<io::SceneTensors>(scene));
  }
  void Collate() {
    std::vector<const io::SceneTensors*> ptrs;
    for (const auto& s : scenes) ptrs.push_back(s.get());
    batch = io::CollateScenes(ptrs);
    pairs.clear();
    for (int s = 0; s < batch.num_scenes(); ++s) {
      for (int j = batch.actor_offset[s] + 1; j < batch.actor_offset[s + 1]; ++j) {
        pairs.push_back({batch.actor_offset[s], j});
      }
    }
  }
};

// Small synthetic scenes: `actors` actors, about `nodes` lane nodes in a
// 20 m box (so M2A pairs exist within 12 m).
inline io::SceneTensors SmallScene(int actors, int nodes, uint64_t seed) {
  SyntheticSceneOptions o;
  o.actors = actors;
  o.lane_nodes = nodes;
  o.box = 20.0;
  o.nodes_per_lane = 4;
  return MakeSyntheticScene(o, seed);
}

}  // namespace ssli::nets::test
