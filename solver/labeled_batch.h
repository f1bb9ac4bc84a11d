// One batch of labeled scenes for the network, read from a dataset cache
// (io/dataset_cache.h) when it is needed: the scenes' tensors, their
// collated SceneBatch, and -- when pretext labels are wanted -- the
// target's interacting pairs A_T (the `kept` pairs of each scene's
// kSectionInteractionLabels section, interact/interaction_section.h) as
// rows of the batch with their SPEC §4 labels.
//
// Memory stays flat whatever the dataset size: only the batch's scenes are
// held, and a LabeledBatch reused across steps reuses its buffers.
//
//   LabeledBatch batch;
//   if (!batch.Read(cache, sample_indices, /*with_pairs=*/true, &error)) ...
//   net.Forward(params, batch.batch(), batch.pairs(), &tape);
//   FutureTruth truth = batch.Truth();
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "interact/pretext_labels.h"
#include "io/dataset_cache.h"
#include "io/scene_tensors.h"
#include "losses/future_truth.h"
#include "nets/ssli_net.h"

namespace ssli::solver {

class LabeledBatch {
 public:
  LabeledBatch() = default;
  LabeledBatch(const LabeledBatch&) = delete;
  LabeledBatch& operator=(const LabeledBatch&) = delete;

  // Reads records `indices` (each in [0, cache.size())) in that order and
  // collates them. With `with_pairs`, every scene must carry interaction
  // labels. False with "<cache>: record <i>: <problem>" for a record that
  // cannot be read (checksum, decoding) or "<cache>: scene <i>: '<name>'
  // ..." for missing or malformed labels; the batch is then empty.
  bool Read(const io::DatasetCacheReader& cache, std::span<const int64_t> indices, bool with_pairs,
            std::string* error);

  const io::SceneBatch& batch() const { return batch_; }
  int num_scenes() const { return batch_.num_scenes(); }
  const io::SceneTensors& scene(int s) const { return scenes_[s].tensors; }
  // The cache record of scene s.
  int64_t record(int s) const { return records_[s]; }
  // Row of scene s's target (its actor row 0) in the batch.
  int target_row(int s) const { return batch_.actor_offset[s]; }

  // (target row, j row) of every j in A_T of every scene, scene by scene in
  // the section's order; empty unless read with_pairs.
  const std::vector<nets::ActorPair>& pairs() const { return pairs_; }
  // The labels of pairs()[p] (masked labels have valid = false).
  const std::vector<interact::PretextLabels>& pair_labels() const { return pair_labels_; }

  // The batch's ground-truth futures (SceneBatch::future, future_valid).
  losses::FutureTruth Truth() const;

 private:
  void Clear();

  std::vector<io::CachedScene> scenes_;  // capacity kept across Read() calls
  std::vector<int64_t> records_;
  io::SceneBatch batch_;
  std::vector<nets::ActorPair> pairs_;
  std::vector<interact::PretextLabels> pair_labels_;
};

}  // namespace ssli::solver
