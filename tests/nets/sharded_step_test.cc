// ShardedStep: the sum of shard gradients equals the gradient of the whole
// batch, shard outputs equal the batch outputs, and runs are reproducible.
#include "nets/sharded_step.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "tests/nets/gradient_check.h"
#include "tests/nets/model_fixture.h"

namespace ssli::nets {
namespace {

// sum over actors of (weight of the actor's scene) * (sum of its outputs):
// decomposable over scenes, so each shard computes its own part.
Var<double> SceneWeightedSum(const NetOutputs<double>& out, const io::SceneBatch& batch,
                             int first_scene) {
  Tape<double>* tape = out.reg.tape();
  Var<double> w_reg = tape->Constant(out.reg.rows(), out.reg.cols());
  for (int a = 0; a < out.reg.rows(); ++a) {
    const double w = 1.0 + 0.1 * (first_scene + batch.actor_scene[a]);
    for (int j = 0; j < out.reg.cols(); ++j) {
      w_reg.mutable_value()[static_cast<int64_t>(a) * out.reg.cols() + j] = w * std::sin(j);
    }
  }
  Var<double> loss = Add(Sum(Mul(out.reg, w_reg)), Sum(out.cls));
  for (const Var<double>& p : out.pretext) loss = Add(loss, Sum(p));
  return loss;
}

class ShardedStepTest : public ::testing::Test {
 protected:
  ShardedStepTest() : net_(test::SmallConfig()) {
    for (int i = 0; i < 5; ++i) scenes_.push_back(test::SmallScene(2 + i % 3, 30, 80 + i));
    for (const io::SceneTensors& s : scenes_) {
      ptrs_.push_back(&s);
      pairs_.emplace_back();
      for (int j = 1; j < s.num_actors(); ++j) pairs_.back().push_back({0, j});
    }
  }
  // One step on `shards` shards run by `threads` threads, from zeroed
  // gradients: the sum of reg (and with `pretext`, of the closest-distance
  // output, swept with the pretext mask); the parameters' gradient after it.
  std::vector<float> StepGradient(Parameters<float>* params, int threads, int shards,
                                  bool pretext) {
    params->ZeroGradients();
    ShardedStep<float> step(net_, threads, shards);
    step.Forward(*params, ptrs_, pairs_);
    EXPECT_EQ(step.num_shards(), shards);
    step.Backward(params, [&](int s) {
      std::vector<ShardLoss<float>> losses = {{Sum(step.outputs(s).reg)}};
      if (pretext) {
        losses.push_back({Sum(step.outputs(s).pretext[1]), SsliNet::PretextGradientMask()});
      }
      return losses;
    });
    return std::vector<float>(params->gradients(), params->gradients() + params->size());
  }
  std::vector<io::SceneTensors> scenes_;
  std::vector<const io::SceneTensors*> ptrs_;
  std::vector<std::vector<ActorPair>> pairs_;
  SsliNet net_;
};

TEST_F(ShardedStepTest, ShardGradientsSumToTheBatchGradient) {
  Parameters<double> params(net_.layout());
  test::RandomizeParameters(81, &params);
  // Whole batch on one tape.
  io::SceneBatch batch = io::CollateScenes(ptrs_);
  std::vector<ActorPair> pairs;
  for (int s = 0; s < 5; ++s) {
    for (const ActorPair& p : pairs_[s]) {
      pairs.push_back({p.target + batch.actor_offset[s], p.other + batch.actor_offset[s]});
    }
  }
  Tape<double> tape;
  NetOutputs<double> whole = net_.Forward(params, batch, pairs, &tape);
  tape.Backward(SceneWeightedSum(whole, batch, 0));
  const std::vector<double> expect(params.gradients(), params.gradients() + params.size());

  for (int shards : {2, 3}) {
    params.ZeroGradients();
    ShardedStep<double> step(net_, shards);
    step.Forward(params, ptrs_, pairs_);
    ASSERT_EQ(step.num_shards(), shards);
    for (int s = 0; s < shards; ++s) {
      // Shard outputs are the batch's rows of the shard's scenes.
      const int row0 = batch.actor_offset[step.first_scene(s)];
      const Var<double>& reg = step.outputs(s).reg;
      for (int64_t i = 0; i < reg.size(); ++i) {
        ASSERT_NEAR(reg.value()[i], whole.reg.value()[row0 * reg.cols() + i], 1e-12);
      }
    }
    step.Backward(&params, [&](int s) {
      return std::vector<ShardLoss<double>>{
          {SceneWeightedSum(step.outputs(s), step.batch(s), step.first_scene(s))}};
    });
    double worst = 0;
    for (int64_t i = 0; i < params.size(); ++i) {
      worst = std::max(
          worst, std::abs(params.gradients()[i] - expect[i]) / std::max(1.0, std::abs(expect[i])));
    }
    EXPECT_LT(worst, 1e-10) << shards << " shards";
  }
}

TEST(DefaultShardCountTest, AboutFourScenesAShardAMultipleOfTheWorkers) {
  // ceil(scenes / 4), at least 1, rounded up to a multiple of the workers.
  EXPECT_EQ(DefaultShardCount(32, 1), 8);
  EXPECT_EQ(DefaultShardCount(32, 2), 8);
  EXPECT_EQ(DefaultShardCount(32, 4), 8);
  EXPECT_EQ(DefaultShardCount(32, 8), 8);
  EXPECT_EQ(DefaultShardCount(32, 3), 9);
  EXPECT_EQ(DefaultShardCount(32, 16), 16);
  EXPECT_EQ(DefaultShardCount(33, 1), 9);
  EXPECT_EQ(DefaultShardCount(33, 2), 10);
  EXPECT_EQ(DefaultShardCount(5, 1), 2);
  EXPECT_EQ(DefaultShardCount(4, 1), 1);
  EXPECT_EQ(DefaultShardCount(4, 2), 2);
  EXPECT_EQ(DefaultShardCount(1, 1), 1);
  EXPECT_EQ(DefaultShardCount(0, 1), 1);
}

// What makes the default shard count's results independent of the thread
// count: the same shards on one thread or two give the same bits.
TEST_F(ShardedStepTest, TheSameShardsOnOneOrTwoThreadsGiveTheSameBits) {
  Parameters<float> params(net_.layout());
  params.Initialize(83);
  const std::vector<float> one = StepGradient(&params, 1, /*shards=*/3, /*pretext=*/false);
  const std::vector<float> two = StepGradient(&params, 2, /*shards=*/3, /*pretext=*/false);
  ASSERT_EQ(two.size(), one.size());
  ASSERT_EQ(std::memcmp(two.data(), one.data(), sizeof(float) * one.size()), 0);
}

TEST_F(ShardedStepTest, RepeatedStepsAreBitIdentical) {
  Parameters<float> params(net_.layout());
  params.Initialize(82);
  const std::vector<float> first = StepGradient(&params, 2, /*shards=*/2, /*pretext=*/true);
  const std::vector<float> g = StepGradient(&params, 2, /*shards=*/2, /*pretext=*/true);
  for (size_t i = 0; i < g.size(); ++i) ASSERT_EQ(g[i], first[i]) << i;
  // The pretext loss went only where the mask allows.
  EXPECT_GT(params.BlockGradientNorm(PretextHeadBlock(interact::PretextTask::kClosestDistance)), 0);
  EXPECT_EQ(params.BlockGradientNorm(PretextHeadBlock(interact::PretextTask::kRangeGap)), 0);
}

}  // namespace
}  // namespace ssli::nets
