#include "nets/sharded_step.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <thread>

namespace ssli::nets {
namespace {

double ThreadSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Pairs of rows of `a` and `b` within `distance` (as BuildAttentionPairs).
int64_t PairsWithin(const io::MatrixXfR& a, const io::MatrixXfR& b, double distance) {
  int64_t pairs = 0;
  const double max_sq = distance * distance;
  for (int i = 0; i < a.rows(); ++i) {
    for (int j = 0; j < b.rows(); ++j) {
      const double dx = static_cast<double>(a(i, 0)) - b(j, 0);
      const double dy = static_cast<double>(a(i, 1)) - b(j, 1);
      if (dx * dx + dy * dy <= max_sq) ++pairs;
    }
  }
  return pairs;
}

// Forward GEMM work of a scene in MFLOP, from the per-item counts of the
// SPEC §5 model (128 channels): MapNet 1.1 per lane node; ActorNet 8.5,
// header 1.3, the per-agent parts of M2A 0.33 and of A2A 0.8 per actor;
// M2A 0.13 per (actor, node) pair, A2A 0.26 per actor pair. The backward
// pass costs about twice its forward pass everywhere.
double SceneWork(const io::SceneTensors& s, const NetConfig& config) {
  const double actors = s.num_actors();
  const double m2a_pairs =
      static_cast<double>(PairsWithin(s.ctrs, s.graph.ctrs, config.m2a_distance));
  const double a2a_pairs =
      config.use_a2a ? static_cast<double>(PairsWithin(s.ctrs, s.ctrs, config.a2a_distance)) : 0.0;
  return 1.1 * s.graph.num_nodes() + 11.0 * actors + 0.13 * m2a_pairs + 0.26 * a2a_pairs + 1.0;
}

}  // namespace

int DefaultShardCount(int scenes, int workers) {
  CHECK_GE(workers, 1);
  const int wanted = std::max(1, (std::max(scenes, 0) + kScenesPerShard - 1) / kScenesPerShard);
  return std::max(1, (wanted + workers - 1) / workers) * workers;
}

template <typename T>
ShardedStep<T>::ShardedStep(const SsliNet& net, int threads, int shards)
    : net_(net), threads_(threads), max_shards_(shards > 0 ? shards : threads) {
  CHECK_GE(threads, 1);
  shards = max_shards_;
  for (int s = 0; s < shards; ++s) {
    tapes_.push_back(std::make_unique<Tape<T>>());
    gradients_.emplace_back(net.layout().size(), T(0));
  }
}

template <typename T>
void ShardedStep<T>::Forward(const Parameters<T>& params,
                             std::span<const io::SceneTensors* const> scenes,
                             std::span<const std::vector<ActorPair>> scene_pairs, bool recording) {
  CHECK(scene_pairs.empty() || scene_pairs.size() == scenes.size())
      << "one pair list per scene (or none)";
  // Contiguous shards with about equal cumulative work.
  std::vector<double> work;
  double total = 0;
  for (const io::SceneTensors* s : scenes) {
    work.push_back(SceneWork(*s, net_.config()));
    total += work.back();
  }
  const int count = std::max(1, std::min<int>(max_shards_, static_cast<int>(scenes.size())));
  shards_.assign(count, Shard());
  // Boundary k goes where the cumulative work is closest to k/count of the
  // total, keeping at least one scene per shard.
  const int num_scenes = static_cast<int>(scenes.size());
  std::vector<double> cumulative(num_scenes + 1, 0.0);
  for (int i = 0; i < num_scenes; ++i) cumulative[i + 1] = cumulative[i] + work[i];
  std::vector<int> bounds = {0};
  for (int k = 1; k < count; ++k) {
    const double target = total * k / count;
    int best = bounds.back() + 1;
    for (int b = best; b <= num_scenes - (count - k); ++b) {
      if (std::abs(cumulative[b] - target) < std::abs(cumulative[best] - target)) best = b;
    }
    bounds.push_back(best);
  }
  bounds.push_back(num_scenes);
  CHECK_EQ(static_cast<int>(bounds.size()), count + 1);

  for (int s = 0; s < count; ++s) {
    Shard& shard = shards_[s];
    shard.first_scene = bounds[s];
    std::vector<const io::SceneTensors*> part(scenes.begin() + bounds[s],
                                              scenes.begin() + bounds[s + 1]);
    shard.own_batch = io::CollateScenes(part);
    for (int i = bounds[s]; i < bounds[s + 1] && !scene_pairs.empty(); ++i) {
      const int offset = shard.own_batch.actor_offset[i - bounds[s]];
      for (const ActorPair& p : scene_pairs[i]) {
        shard.own_pairs.push_back({p.target + offset, p.other + offset});
      }
    }
    shard.batch = &shard.own_batch;
    shard.pairs = &shard.own_pairs;
  }
  RunForward(params, recording);
}

template <typename T>
void ShardedStep<T>::Forward(const Parameters<T>& params,
                             std::span<const io::SceneBatch* const> batches,
                             std::span<const std::vector<ActorPair>* const> pairs, bool recording) {
  CHECK_EQ(batches.size(), pairs.size()) << "one pair list per shard";
  CHECK(!batches.empty() && static_cast<int>(batches.size()) <= max_shards_)
      << batches.size() << " shards for a step of " << max_shards_;
  shards_.assign(batches.size(), Shard());
  int first_scene = 0;
  for (size_t s = 0; s < batches.size(); ++s) {
    shards_[s].first_scene = first_scene;
    shards_[s].batch = batches[s];
    shards_[s].pairs = pairs[s];
    first_scene += batches[s]->num_scenes();
  }
  RunForward(params, recording);
}

template <typename T>
void ShardedStep<T>::RunForward(const Parameters<T>& params, bool recording) {
  const int count = num_shards();
  seconds_.assign(count, 0.0);
  omp_set_max_active_levels(1);  // kernels run single-threaded inside a shard
#pragma omp parallel for num_threads(std::min(threads_, count)) schedule(dynamic, 1)
  for (int s = 0; s < count; ++s) {
    const double t0 = ThreadSeconds();
    Tape<T>& tape = *tapes_[s];
    tape.Reset();
    tape.set_recording(recording);
    tape.set_parameter_gradients(gradients_[s].data());
    shards_[s].outputs = net_.Forward(params, *shards_[s].batch, *shards_[s].pairs, &tape);
    seconds_[s] += ThreadSeconds() - t0;
  }
}

template <typename T>
void ShardedStep<T>::RunBackward(
    int s, const std::function<std::vector<ShardLoss<T>>(int shard)>& make_losses,
    SweepListener<T>* listener, bool caller) {
  const double t0 = ThreadSeconds();
  std::fill(gradients_[s].begin(), gradients_[s].end(), T(0));
  const std::vector<ShardLoss<T>> losses = make_losses(s);
  for (size_t l = 0; l < losses.size(); ++l) {
    if (listener == nullptr || l + 1 < losses.size()) {
      tapes_[s]->Backward(losses[l].loss, losses[l].mask);
      continue;
    }
    listener->LastSweepStarts(s, *tapes_[s]);
    tapes_[s]->ObservedBackward(losses[l].loss, losses[l].mask, [&](int64_t first_done) {
      listener->SweepReached(s, first_done);
      if (caller) listener->Poll();
    });
  }
  if (listener != nullptr && losses.empty()) {
    listener->LastSweepStarts(s, *tapes_[s]);
    listener->SweepReached(s, 0);
  }
  seconds_[s] += ThreadSeconds() - t0;
}

template <typename T>
void ShardedStep<T>::Backward(
    Parameters<T>* params, const std::function<std::vector<ShardLoss<T>>(int shard)>& make_losses,
    SweepListener<T>* listener) {
  const int count = num_shards();
  CHECK_GT(count, 0) << "Backward before Forward";
  omp_set_max_active_levels(1);
  if (listener == nullptr) {
#pragma omp parallel for num_threads(std::min(threads_, count)) schedule(dynamic, 1)
    for (int s = 0; s < count; ++s) RunBackward(s, make_losses, nullptr, false);
  } else {
    // The calling thread (the team's thread 0) polls the listener between
    // its own steps and, once out of shards, until the other threads finish.
    std::atomic<int> finished = 0;
#pragma omp parallel num_threads(std::min(threads_, count))
    {
      const bool caller = omp_get_thread_num() == 0;
#pragma omp for schedule(dynamic, 1) nowait
      for (int s = 0; s < count; ++s) {
        RunBackward(s, make_losses, listener, caller);
        finished.fetch_add(1, std::memory_order_release);
      }
      while (caller && finished.load(std::memory_order_acquire) < count) {
        listener->Poll();
        std::this_thread::sleep_for(std::chrono::microseconds(20));
      }
    }
  }
  if (params == nullptr) return;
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
