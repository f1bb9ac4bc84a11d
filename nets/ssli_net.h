// The SSL-Interactions network (SPEC §5, paper §V-C): ActorNet and MapNet
// encoders, M2A (lane nodes -> actors, 2 attention blocks, 12 m), A2A (actors
// -> actors, 4 blocks, 100 m; absent in the no-A2A variant), the K = 6
// trajectory header with its confidence branch, and up to four pretext heads
// on the A2A features of (target, interacting agent) pairs.
//
// Parameters are grouped in the blocks of NetBlock (always the first nine,
// in that order, some possibly empty; kTaskWeightsBlock as a tenth only
// with NetConfig::task_weighting = kUncertainty), so block ids are the enum
// values. The stop-gradient of SPEC §6 is a backward sweep restricted to
// PretextGradientMask(): one forward pass, then
//
//   NetOutputs<float> out = net.Forward(params, batch, pairs, &tape);
//   tape.Backward(main_loss);                                    // every block
//   tape.Backward(pretext_loss, SsliNet::PretextGradientMask()); // A2A + heads only
//
// leaves ActorNet, MapNet, M2A and the header with exactly the main loss's
// gradient. BackwardPretext() is that second sweep for the per-task losses,
// weighted by fixed lambdas or by the learned task weights:
//
//   std::vector<PretextTerm<float>> terms = {{.task = 0, .loss = rg_loss}, ...};
//   double pretext_total = net.BackwardPretext(&params, terms, &tape);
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
  kFirstPretextBlock,  // one head block per PretextTask, in table order: PretextHeadBlock()
  kNumNetBlocks = kFirstPretextBlock + interact::kNumPretextTasks,  // the blocks every net has
  // The learned log-variances s_t (NetConfig::task_weighting =
  // kUncertainty): "task_weights.rg", ... one 1 x 1 parameter per pretext
  // head, initialised to 0 (weight exp(-s_t) = 1). Only such nets have it.
  kTaskWeightsBlock = kNumNetBlocks,
};
// The parameter block of `task`'s head (named by its table row's head_block).
constexpr NetBlock PretextHeadBlock(interact::PretextTask task) {
  return static_cast<NetBlock>(kFirstPretextBlock + static_cast<int>(task));
}
// "actor_net", "map_net", "m2a", "a2a", "header", "pretext_rg", ...,
// "task_weights".
const char* NetBlockName(NetBlock block);

// A (target, interacting agent) pair for the pretext heads: rows of the
// batch's actor matrices (SceneBatch), both in the same scene.
struct ActorPair {
  int target = 0;
  int other = 0;
};

// One pretext task's loss in the SPEC §6 total, for BackwardPretext().
template <typename T>
struct PretextTerm {
  int task = 0;       // PretextTask
  Var<T> loss;        // 1 x 1, L_t on the forward pass's tape
  double lambda = 1;  // the fixed lambda_t (losses::LossWeights::lambda)
  // False when no pair of the batch was scored for the task (loss is the
  // constant 0): the task then has no data, and with learned weights its
  // term is 0 too (no s_t regulariser, s_t gets no gradient).
  bool scored = true;
};

template <typename T>
struct NetOutputs {
  Var<T> actor_features;  // (N, actor_width): A2A output (M2A output without A2A)
  Var<T> reg;             // (N, K*T*2), see HeaderOutputs
  Var<T> cls;             // (N, K)
  // Per PretextTask: (P, K * TaskInfo(task).outputs), mode k at columns
  // [k * outputs, (k+1) * outputs); invalid when the task is off.
  std::array<Var<T>, interact::kNumPretextTasks> pretext;
};

// Which lane nodes MapNet computes. Its output is read only by M2A, so
// kReadByM2A (the default) runs each block on the rows that reach a node
// within m2a_distance of an actor (map_rows.h) and gives the same outputs
// up to float rounding; kAll runs every node (the reference order, for
// tests and benchmarks).
enum class MapNetRows { kReadByM2A, kAll };

class SsliNet {
 public:
  // CHECKs config.IsValid().
  explicit SsliNet(const NetConfig& config);
  SsliNet(const SsliNet&) = delete;
  SsliNet& operator=(const SsliNet&) = delete;

  const NetConfig& config() const { return config_; }
  const ParameterLayout& layout() const { return layout_; }
  MapNetRows map_net_rows() const { return map_net_rows_; }
  void set_map_net_rows(MapNetRows rows) { map_net_rows_ = rows; }

  // Runs the network on `batch` (its scene tensors must outlive the tape's
  // use). `pairs` are needed only for enabled pretext heads. Every op is
  // recorded in its block's scope.
  template <typename T>
  NetOutputs<T> Forward(const Parameters<T>& params, const io::SceneBatch& batch,
                        std::span<const ActorPair> pairs, Tape<T>* tape) const;

  // SPEC §6: the blocks a pretext loss may reach (A2A, the four heads, and
  // the learned task weights).
  static BlockMask PretextGradientMask();

  // Whether the net learns its task weights (the task_weights block).
  bool has_task_weights() const { return config_.task_weighting == TaskWeighting::kUncertainty; }
  // The parameter of s_t for `task`: valid iff has_task_weights() and the
  // net has that task's head.
  ParameterId task_log_variance(int task) const;
  // exp(-s_t) for a learned weight, 1 otherwise: the factor on lambda_t.
  template <typename T>
  double TaskWeight(const Parameters<T>& params, int task) const;

  // The weighted pretext part of the total, from the terms' loss values:
  //   fixed:    sum_t lambda_t L_t
  //   learned:  sum_t (exp(-s_t) lambda_t L_t + s_t)   (Kendall et al. 2018)
  // (unscored terms count 0). Each task at most once; a learned task must
  // have its head.
  template <typename T>
  double PretextTotal(const Parameters<T>& params, std::span<const PretextTerm<T>> terms) const;
  // The per-task value of PretextTotal: lambda_t L_t, or exp(-s_t)
  // lambda_t L_t + s_t.
  template <typename T>
  double WeightedPretextTerm(const Parameters<T>& params, const PretextTerm<T>& term) const;

  // Adds the gradient of PretextTotal(): one backward sweep of the terms on
  // `tape` restricted to PretextGradientMask(), each seeded with its weight
  // lambda_t (fixed) or exp(-s_t) lambda_t (learned), then, for learned
  // weights, the analytic d/ds_t = 1 - exp(-s_t) lambda_t L_t of each scored
  // term into the task_weights gradient (tape->parameter_gradients() when
  // set, params' gradients otherwise -- where the tape's parameter adjoints
  // go). Terms whose loss needs no gradient are skipped in the sweep.
  // Returns PretextTotal().
  template <typename T>
  double BackwardPretext(Parameters<T>* params, std::span<const PretextTerm<T>> terms,
                         Tape<T>* tape) const;

 private:
  NetConfig config_;
  ParameterLayout layout_;
  std::optional<ActorNet> actor_net_;
  std::optional<MapNet> map_net_;
  std::vector<Attention> m2a_;
  std::vector<Attention> a2a_;
  std::optional<Header> header_;
  std::array<std::optional<PretextHead>, interact::kNumPretextTasks> pretext_;
  std::array<ParameterId, interact::kNumPretextTasks> log_variance_;
  MapNetRows map_net_rows_ = MapNetRows::kReadByM2A;

  // MapNet's output on the rows M2A reads, and the M2A pairs renumbered
  // to those rows.
  template <typename T>
  Var<T> ReadMapRows(const Parameters<T>& params, const io::SceneBatch& batch, Tape<T>* tape,
                     AttentionPairs<T>* m2a_pairs) const;
};

}  // namespace ssli::nets
