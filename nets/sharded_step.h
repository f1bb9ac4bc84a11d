// Data-parallel forward and backward over scene shards, one thread each.
//
// Scenes are independent in the network (norms are per row or per sample),
// so a batch can be split into contiguous shards of about equal work, each
// run on its own tape by its own thread with single-threaded kernels, and
// the shards' gradients summed: one fork and one join per pass instead of
// one per op, which is what makes two cores pay off. Each shard's parameter
// adjoints go to a private gradient vector; Backward() adds them to the
// Parameters' gradients in shard order, so results are deterministic for a
// given shard count (they differ from the unsharded pass only by rounding).
// Losses that normalise over the whole batch compute their normalisers from
// all shards' outputs between Forward() and Backward().
//
//   ShardedStep<float> step(net, /*threads=*/2);
//   step.Forward(params, scenes, scene_pairs);
//   step.Backward(&params, [&](int s) {
//     return std::vector<ShardLoss<float>>{{MainLoss(step.outputs(s)), BlockMask::All()}};
//   });
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "io/scene_tensors.h"
#include "nets/ssli_net.h"

namespace ssli::nets {

template <typename T>
struct ShardLoss {
  Var<T> loss;  // scalar on the shard's tape
  BlockMask mask = BlockMask::All();
};

// Follows the shards' last backward sweeps, to overlap work with them (the
// gradient sum across ranks, solver/overlapped_gradient_sum.h). Shard
// methods run on the shard's thread; Poll() runs only on the thread that
// called ShardedStep::Backward, between the steps of the shards it sweeps
// and while it waits for the other threads.
template <typename T>
class SweepListener {
 public:
  virtual ~SweepListener() = default;
  // Shard `shard`'s gradient vector holds all but what its last sweep adds;
  // `tape` tells where that sweep will write (Tape::parameter_leaves()).
  virtual void LastSweepStarts(int shard, const Tape<T>& tape) = 0;
  // Steps [first_done, tape.num_steps()) of the shard's last sweep have run;
  // 0 when the shard's backward is over.
  virtual void SweepReached(int shard, int64_t first_done) = 0;
  virtual void Poll() = 0;
};

// Scenes per shard that DefaultShardCount aims at: on SUMO batches of 32
// (~1,300 lane nodes a scene) shards of 4 scenes took the training step
// from 408-411 to 394 ms (f32) against one shard per thread, because a
// shard's activations then stay in cache between the passes over them
// (docs/kernels.md, "Shards that fit in cache").
inline constexpr int kScenesPerShard = 4;

// The shard count of a batch of `scenes` run by `workers` (ranks x threads)
// when none is given: about kScenesPerShard scenes a shard, at least one
// shard per worker, rounded up to a multiple of `workers` so that each gets
// as many. It depends on `workers` only where workers do not divide
// ceil(scenes / kScenesPerShard): a batch of 32 gets 8 shards on 1, 2, 4 or
// 8 workers, and so the same bits.
int DefaultShardCount(int scenes, int workers);

template <typename T>
class ShardedStep {
 public:
  // `net` outlives this object. The batch is split into `shards` parts run
  // by `threads` threads (default: one shard per thread); with more shards
  // than threads, threads take the next shard when they finish one, which
  // evens out shards of unequal cost. Results depend on the shard count only.
  ShardedStep(const SsliNet& net, int threads, int shards = 0);

  // Splits `scenes` (each with its pretext pairs in scene-local actor rows,
  // or an empty list) into at most `shards` contiguous shards and runs
  // net.Forward on each in parallel. With recording off, the tapes record
  // nothing (inference). Scenes must outlive the step's use of them.
  void Forward(const Parameters<T>& params, std::span<const io::SceneTensors* const> scenes,
               std::span<const std::vector<ActorPair>> scene_pairs, bool recording = true);
  // Runs net.Forward on shards the caller has split and collated: shard s
  // is batches[s] with pairs[s] (batch rows). Both must outlive the step's
  // use of them; first_scene() counts the scenes of the shards before.
  void Forward(const Parameters<T>& params, std::span<const io::SceneBatch* const> batches,
               std::span<const std::vector<ActorPair>* const> pairs, bool recording = true);

  int num_shards() const { return static_cast<int>(shards_.size()); }
  // Scenes [first_scene(s), first_scene(s + 1)) form shard s.
  int first_scene(int shard) const { return shards_.at(shard).first_scene; }
  const io::SceneBatch& batch(int shard) const { return *shards_.at(shard).batch; }
  const std::vector<ActorPair>& pairs(int shard) const { return *shards_.at(shard).pairs; }
  const NetOutputs<T>& outputs(int shard) const { return shards_.at(shard).outputs; }
  Tape<T>& tape(int shard) { return *tapes_.at(shard); }

  // Runs make_losses(shard) on each shard's thread (it records the losses on
  // tape(shard)), sweeps every loss back with its mask into the shard's
  // gradient vector, then adds those to params->gradients() in shard order
  // (with params null, the caller sums gradient(s) itself).
  // With a listener, each shard's last loss is swept with progress reports
  // (the arithmetic is the same).
  void Backward(Parameters<T>* params,
                const std::function<std::vector<ShardLoss<T>>(int shard)>& make_losses,
                SweepListener<T>* listener = nullptr);

  // Shard s's parameter gradient of the last Backward (zeroed before
  // make_losses(s) runs, so make_losses may sweep into it too).
  std::vector<T>& gradient(int shard) { return gradients_.at(shard); }

  // Peak tape memory summed over the shards.
  size_t peak_bytes() const;
  // Thread CPU seconds each shard spent in the last Forward + Backward (load balance).
  const std::vector<double>& shard_seconds() const { return seconds_; }

 private:
  struct Shard {
    int first_scene = 0;
    io::SceneBatch own_batch;  // collated by the step (scene-list Forward)
    std::vector<ActorPair> own_pairs;
    const io::SceneBatch* batch = nullptr;  // own_batch or the caller's
    const std::vector<ActorPair>* pairs = nullptr;
    NetOutputs<T> outputs;
  };
  const SsliNet& net_;
  int threads_;
  int max_shards_;
  void RunForward(const Parameters<T>& params, bool recording);
  void RunBackward(int shard,
                   const std::function<std::vector<ShardLoss<T>>(int shard)>& make_losses,
                   SweepListener<T>* listener, bool caller);

  std::vector<Shard> shards_;
  std::vector<std::unique_ptr<Tape<T>>> tapes_;
  std::vector<std::vector<T>> gradients_;
  std::vector<double> seconds_;
};

extern template class ShardedStep<float>;
extern template class ShardedStep<double>;

}  // namespace ssli::nets
