// The SSL-Interactions network (SPEC §5, paper §V-C): ActorNet and MapNet
// encoders, M2A (lane nodes -> actors, 2 attention blocks, 12 m), A2A (actors
// -> actors, 4 blocks, 100 m; absent in the no-A2A variant), the K = 6
// trajectory header with its confidence branch, and up to four pretext heads
// on the A2A features of (target, interacting agent) pairs.
//
// Parameters are grouped in the blocks of NetBlock (always all nine, in that
// order, some possibly empty), so block ids are the enum values. The
// stop-gradient of SPEC §6 is a backward sweep restricted to
// PretextGradientMask(): one forward pass, then
//
//   NetOutputs<float> out = net.Forward(params, batch, pairs, &tape);
//   tape.Backward(main_loss);                                    // every block
//   tape.Backward(pretext_loss, SsliNet::PretextGradientMask()); // A2A + heads only
//
// leaves ActorNet, MapNet, M2A and the header with exactly the main loss's
// gradient.
//
//   SsliNet net(NetConfig{});
//   Parameters<float> params(net.layout());
//   params.Initialize(seed);
//   LOG(INFO) << net.layout().Summary();
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/scene_tensors.h"
#include "nets/actor_net.h"
#include "nets/attention.h"
#include "nets/header.h"
#include "nets/map_net.h"
#include "nets/net_config.h"
#include "nets/pretext_head.h"

namespace ssli::nets {

enum NetBlock : int {
  kActorNetBlock = 0,
  kMapNetBlock,
  kM2ABlock,
  kA2ABlock,
  kHeaderBlock,
  kPretextRgBlock,  // kPretextRgBlock + task for PretextTask `task`
  kPretextCdBlock,
  kPretextDmBlock,
  kPretextTiBlock,
  kNumNetBlocks,
};
// "actor_net", "map_net", "m2a", "a2a", "header", "pretext_rg", ...
const char* NetBlockName(NetBlock block);

// A (target, interacting agent) pair for the pretext heads: rows of the
// batch's actor matrices (SceneBatch), both in the same scene.
struct ActorPair {
  int target = 0;
  int other = 0;
};

template <typename T>
struct NetOutputs {
  Var<T> actor_features;  // (N, actor_width): A2A output (M2A output without A2A)
  Var<T> reg;             // (N, K*T*2), see HeaderOutputs
  Var<T> cls;             // (N, K)
  // Per PretextTask: (P, K * kPretextOutputs[task]), mode k at columns
  // [k * outputs, (k+1) * outputs); invalid when the task is off.
  std::array<Var<T>, kNumPretextTasks> pretext;
};

class SsliNet {
 public:
  // CHECKs config.IsValid().
  explicit SsliNet(const NetConfig& config);
  SsliNet(const SsliNet&) = delete;
  SsliNet& operator=(const SsliNet&) = delete;

  const NetConfig& config() const { return config_; }
  const ParameterLayout& layout() const { return layout_; }

  // Runs the network on `batch` (its scene tensors must outlive the tape's
  // use). `pairs` are needed only for enabled pretext heads. Every op is
  // recorded in its block's scope.
  template <typename T>
  NetOutputs<T> Forward(const Parameters<T>& params, const SceneBatch& batch,
                        std::span<const ActorPair> pairs, Tape<T>* tape) const;

  // SPEC §6: the blocks a pretext loss may reach (A2A and the four heads).
  static BlockMask PretextGradientMask();

 private:
  NetConfig config_;
  ParameterLayout layout_;
  std::optional<ActorNet> actor_net_;
  std::optional<MapNet> map_net_;
  std::vector<Attention> m2a_;
  std::vector<Attention> a2a_;
  std::optional<Header> header_;
  std::array<std::optional<PretextHead>, kNumPretextTasks> pretext_;
};

}  // namespace ssli::nets
