// Can A2A learn interaction at all? On the synthetic crossing scenes
// (tools/crossing_scenes.h) the target stops before a conflict point exactly
// when a crossing agent will reach it first; its own past is the same either
// way. Trained side by side from the same seed, on the same batches, the
// baseline must predict the target clearly better than no-A2A, which can
// only spread its modes over the possible stopping points. The scenes go
// through the whole pipeline: CSV files, preprocessing (target frame),
// cache, `ssli train`'s TrainNetwork and its validation.
// (The full-size version is bench/crossing_probe.sh.)
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "io/cache_builder.h"
#include "nets/kernels/kernels.h"
#include "solver/net_trainer.h"
#include "tests/solver/net_test_util.h"
#include "tests/solver/test_dir.h"
#include "tools/crossing_scenes.h"

namespace ssli::solver {
namespace {

constexpr int kTrainScenes = 4096;
constexpr int kValScenes = 256;
constexpr int kWidth = 32;
constexpr int kSteps = 1500;

std::string CrossingCache(const std::string& dir, const std::string& split, int scenes,
                          uint64_t seed) {
  tools::CrossingSceneOptions scene_options;
  scene_options.out_dir = dir + "/" + split;
  scene_options.scenes = scenes;
  scene_options.seed = seed;
  tools::CrossingSceneSummary scene_summary;
  std::string error;
  EXPECT_TRUE(tools::WriteCrossingScenes(scene_options, &scene_summary, &error)) << error;
  io::CacheBuildOptions cache_options;
  cache_options.inputs = io::ListSceneFiles(scene_options.out_dir, &error);
  cache_options.output_path = dir + "/" + split + ".cache";
  cache_options.jobs = 1;
  cache_options.show_progress = false;
  io::CacheBuildSummary cache_summary;
  EXPECT_TRUE(io::BuildDatasetCache(cache_options, &cache_summary, &error)) << error;
  EXPECT_EQ(cache_summary.scenes_written, scenes) << cache_summary.Table();
  return cache_options.output_path;
}

ValidationMetrics TrainAndValidate(const std::string& variant, const std::string& train,
                                   const std::string& val, const std::string& run_dir) {
  NetTrainingOptions o;
  o.train_cache = train;
  o.val_cache = val;
  o.validation = study::TargetValidationScorer();
  o.run_dir = run_dir;
  o.net = test::VariantConfig(variant, "none", kWidth);
  o.adam.batch_size = 32;
  o.adam.max_epochs = 1000;
  o.adam.max_iterations = kSteps;
  o.adam.decay_at_iteration = kSteps * 8 / 9;  // LaneGCN's 32/36 point
  o.adam.seed = 3;
  // One tape, the trajectory the thresholds below were measured on. The
  // shard count changes the gradient's rounding, and the top-1 mode of a
  // 1,500-step run is sensitive to it: with the default 8 shards the
  // baseline's minFDE_1 was 2.21 m on the AVX-512 path but 5.01 m on the
  // AVX2 path (its minFDE_6 0.70 m against no-A2A's 1.18 m on both).
  o.shards = 1;
  o.validate_every_epochs = 0;
  o.show_progress = false;
  NetTrainingResult result;
  std::string error;
  EXPECT_TRUE(TrainNetwork(o, &result, &error)) << error;
  return result.last_validation;
}

TEST(A2aLearnsInteractionTest, BaselineReadsTheCrossingAgentAndNoA2aCannot) {
  nets::kernels::SetNumThreads(1);
  const std::string dir = test::TestDir();
  const std::string train = CrossingCache(dir, "train", kTrainScenes, 1);
  const std::string val = CrossingCache(dir, "val", kValScenes, 2);
  const ValidationMetrics baseline = TrainAndValidate("baseline", train, val, dir + "/baseline");
  const ValidationMetrics no_a2a = TrainAndValidate("no_a2a", train, val, dir + "/no_a2a");
  std::cout << "baseline " << baseline.ToString() << "\nno_a2a   " << no_a2a.ToString() << "\n";
  ASSERT_EQ(baseline.count, kValScenes);
  ASSERT_EQ(no_a2a.count, kValScenes);
  // The most probable mode needs the decision itself: without A2A it is a
  // guess between braking and cruising, metres off (about 5 m here).
  EXPECT_LT(baseline.min_fde_1, 0.6 * no_a2a.min_fde_1);
  // And the six modes cover the outcome better (measured here: 0.64x).
  EXPECT_LT(baseline.min_fde_6, 0.85 * no_a2a.min_fde_6);
}

}  // namespace
}  // namespace ssli::solver
