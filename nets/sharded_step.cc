#include "nets/sharded_step.h"

#include <omp.h>

#include <algorithm>
#include <ctime>

namespace ssli::nets {
namespace {

double ThreadSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Forward GEMM work of a scene, in MFLOP, from the SPEC §5 model's counts:
// MapNet ~1.1 per lane node; ActorNet ~8.5 and M2A ~5 per actor; A2A
// ~0.26 per actor pair (4 blocks, every pair within 100 m).
double SceneWork(const SceneTensors& s) {
  const double actors = s.num_actors();
  return 1.1 * s.graph.num_nodes() + 13.5 * actors + 0.26 * actors * actors + 1.0;
}

}  // namespace

template <typename T>
ShardedStep<T>::ShardedStep(const SsliNet& net, int shards) : net_(net), max_shards_(shards) {
  CHECK_GE(shards, 1);
  for (int s = 0; s < shards; ++s) {
    tapes_.push_back(std::make_unique<Tape<T>>());
    gradients_.emplace_back(net.layout().size(), T(0));
  }
}

template <typename T>
void ShardedStep<T>::Forward(const Parameters<T>& params,
                             std::span<const SceneTensors* const> scenes,
                             std::span<const std::vector<ActorPair>> scene_pairs, bool recording) {
  CHECK(scene_pairs.empty() || scene_pairs.size() == scenes.size())
      << "one pair list per scene (or none)";
  // Contiguous shards with about equal cumulative work.
  double total = 0;
  for (const SceneTensors* s : scenes) total += SceneWork(*s);
  const int count = std::max(1, std::min<int>(max_shards_, static_cast<int>(scenes.size())));
  shards_.assign(count, Shard());
  std::vector<int> bounds = {0};
  double done = 0;
  for (int i = 0; i < static_cast<int>(scenes.size()); ++i) {
    done += SceneWork(*scenes[i]);
    const int remaining_shards = count - static_cast<int>(bounds.size());
    const int remaining_scenes = static_cast<int>(scenes.size()) - (i + 1);
    if (remaining_shards > 0 &&
        (done >= total * static_cast<double>(bounds.size()) / count ||
         remaining_scenes == remaining_shards)) {
      bounds.push_back(i + 1);
    }
  }
  bounds.push_back(static_cast<int>(scenes.size()));
  CHECK_EQ(static_cast<int>(bounds.size()), count + 1);

  for (int s = 0; s < count; ++s) {
    Shard& shard = shards_[s];
    shard.first_scene = bounds[s];
    std::vector<const SceneTensors*> part(scenes.begin() + bounds[s], scenes.begin() + bounds[s + 1]);
    shard.batch = CollateScenes(part);
    for (int i = bounds[s]; i < bounds[s + 1] && !scene_pairs.empty(); ++i) {
      const int offset = shard.batch.actor_offset[i - bounds[s]];
      for (const ActorPair& p : scene_pairs[i]) {
        shard.pairs.push_back({p.target + offset, p.other + offset});
      }
    }
  }
  seconds_.assign(count, 0.0);
  omp_set_max_active_levels(1);  // kernels run single-threaded inside a shard
#pragma omp parallel for num_threads(count) schedule(static, 1)
  for (int s = 0; s < count; ++s) {
    const double t0 = ThreadSeconds();
    Tape<T>& tape = *tapes_[s];
    tape.Reset();
    tape.set_recording(recording);
    tape.set_parameter_gradients(gradients_[s].data());
    shards_[s].outputs = net_.Forward(params, shards_[s].batch, shards_[s].pairs, &tape);
    seconds_[s] += ThreadSeconds() - t0;
  }
}

template <typename T>
void ShardedStep<T>::Backward(Parameters<T>* params,
                              const std::function<std::vector<ShardLoss<T>>(int shard)>& make_losses) {
  const int count = num_shards();
  CHECK_GT(count, 0) << "Backward before Forward";
  omp_set_max_active_levels(1);
#pragma omp parallel for num_threads(count) schedule(static, 1)
  for (int s = 0; s < count; ++s) {
    const double t0 = ThreadSeconds();
    std::fill(gradients_[s].begin(), gradients_[s].end(), T(0));
    for (const ShardLoss<T>& l : make_losses(s)) tapes_[s]->Backward(l.loss, l.mask);
    seconds_[s] += ThreadSeconds() - t0;
  }
  T* g = params->gradients();
  const int64_t n = params->size();
  for (int s = 0; s < count; ++s) {
    const T* gs = gradients_[s].data();
    for (int64_t i = 0; i < n; ++i) g[i] += gs[i];
  }
}

template <typename T>
size_t ShardedStep<T>::peak_bytes() const {
  size_t total = 0;
  for (const auto& tape : tapes_) total += tape->memory().peak_bytes;
  return total;
}

template class ShardedStep<float>;
template class ShardedStep<double>;

}  // namespace ssli::nets
