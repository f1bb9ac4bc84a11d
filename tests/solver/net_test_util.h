// Small networks over the labeled real-sample cache for the net objective,
// trainer and stop-gradient tests.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/dataset_cache.h"
#include "nets/kernels/kernels.h"
#include "nets/net_config.h"
#include "nets/parameters.h"
#include "nets/ssli_net.h"
#include "solver/net_objective.h"
#include "solver/net_trainer.h"
#include "solver/net_variant.h"
#include "study/target_validation.h"
#include "tests/solver/labeled_cache_fixture.h"
#include "tests/solver/test_dir.h"

namespace ssli::solver::test {

// The SPEC §5 architecture of `variant` + `pretext` at width `width`.
inline nets::NetConfig VariantConfig(const std::string& variant, const std::string& pretext,
                                     int width = 16) {
  nets::NetConfig config;
  losses::LossWeights weights;
  std::string error;
  EXPECT_TRUE(MakeNetVariant(variant, pretext, &config, &weights, &error)) << error;
  EXPECT_TRUE(SetNetWidth(width, &config, &error)) << error;
  return config;
}

// Loss weights training every head of `config`.
inline losses::LossWeights AllHeads(const nets::NetConfig& config) {
  losses::LossWeights weights;
  weights.enabled = config.pretext;
  return weights;
}

// A network, its parameters (initialised with `seed`) and its objective
// over `cache`.
struct NetUnderTest {
  NetUnderTest(const nets::NetConfig& config, const io::DatasetCacheReader* cache, uint64_t seed)
      : net(config), params(net.layout()) {
    params.Initialize(seed);
    NetObjectiveOptions options;
    options.weights = AllHeads(config);
    objective = std::make_unique<NetObjective>(&net, cache, options);
  }
  nets::SsliNet net;
  nets::Parameters<float> params;
  std::unique_ptr<NetObjective> objective;

  std::vector<float> Values() const {
    return std::vector<float>(params.values(), params.values() + params.size());
  }
  // The values of the named block of `flat` (this net's layout).
  std::vector<float> Block(const std::vector<float>& flat, const std::string& name) const {
    const int b = net.layout().FindBlock(name);
    EXPECT_GE(b, 0) << name;
    const nets::ParameterBlock& block = net.layout().blocks()[b];
    return std::vector<float>(flat.begin() + block.offset,
                              flat.begin() + block.offset + block.size);
  }
};

// Trainer options for quick runs: width 16, `pretext` heads, batches of 2
// of the five samples (3 per epoch), validation on the same cache, no
// progress output.
inline NetTrainingOptions QuickTraining(const std::string& cache, const std::string& run_dir,
                                        const std::string& pretext = "rg") {
  NetTrainingOptions o;
  o.train_cache = cache;
  o.val_cache = cache;
  o.validation = study::TargetValidationScorer();
  o.run_dir = run_dir;
  o.net = VariantConfig("baseline", pretext);
  o.weights = AllHeads(o.net);
  o.adam.batch_size = 2;
  o.adam.max_epochs = 4;
  o.adam.seed = 7;
  o.show_progress = false;
  return o;
}

// The five labeled real samples in a per-test directory.
class LabeledSamplesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One kernel thread: the machine's cores are shared by parallel tests.
    nets::kernels::SetNumThreads(1);
    dir_ = TestDir();
    cache_path_ = dir_ + "/labeled.cache";
    WriteLabeledCache(cache_path_, SampleNames());
    std::string error;
    ASSERT_TRUE(cache_.Open(cache_path_, &error)) << error;
  }
  std::string dir_;
  std::string cache_path_;
  io::DatasetCacheReader cache_;
};

}  // namespace ssli::solver::test
