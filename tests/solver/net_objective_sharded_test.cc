// NetObjective split into shards (net_objective_sharded.cc): each loss term
// renormalised by its count over the whole batch, so the loss and gradient
// of 2 or 3 shards equal the single-tape pass up to float rounding (for the
// fixed and the learned task weighting), the pretext-only block norms keep
// the stop-gradient, and a short last batch with an empty shard works.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "solver/net_objective.h"
#include "tests/solver/net_test_util.h"

namespace ssli::solver {
namespace {

using test::VariantConfig;

class NetObjectiveShardedTest : public test::LabeledSamplesTest {
 protected:
  // Loss, terms and gradient of `samples` with `shards` shards on 2 threads.
  void Evaluate(const nets::NetConfig& config, int shards, const std::vector<int64_t>& samples,
                ObjectiveEvaluation* evaluation, std::vector<float>* gradient) {
    nets::SsliNet net(config);
    nets::Parameters<float> params(net.layout());
    params.Initialize(5);
    NetObjectiveOptions options;
    options.weights = test::AllHeads(config);
    options.shards = shards;
    options.threads = 2;
    NetObjective objective(&net, &cache_, options);
    EXPECT_EQ(objective.total_shards(), shards);
    gradient->assign(params.size(), 0.0f);
    ASSERT_TRUE(objective.Evaluate(samples, params.values(), evaluation, gradient->data()));
  }

  static double MaxRelative(const std::vector<float>& a, const std::vector<float>& b) {
    double scale = 0, error = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      scale = std::max(scale, std::abs(static_cast<double>(a[i])));
      error = std::max(error, std::abs(static_cast<double>(a[i]) - b[i]));
    }
    return scale > 0 ? error / scale : error;
  }

  void ExpectShardsMatchOneTape(const nets::NetConfig& config) {
    const std::vector<int64_t> samples = {0, 1, 2, 3, 4};
    ObjectiveEvaluation one, two, three;
    std::vector<float> g1, g2, g3;
    Evaluate(config, 1, samples, &one, &g1);
    Evaluate(config, 2, samples, &two, &g2);
    Evaluate(config, 3, samples, &three, &g3);
    for (const ObjectiveEvaluation* e : {&two, &three}) {
      EXPECT_NEAR(e->total, one.total, 1e-5 * std::abs(one.total));
      ASSERT_EQ(e->terms.size(), one.terms.size());
      for (size_t t = 0; t < one.terms.size(); ++t) {
        EXPECT_NEAR(e->terms[t], one.terms[t], 1e-5 * std::abs(one.terms[t]) + 1e-7) << t;
      }
      ASSERT_EQ(e->extra_gradient_norms.size(), one.extra_gradient_norms.size());
      for (size_t b = 0; b < one.extra_gradient_norms.size(); ++b) {
        const double expected = one.extra_gradient_norms[b].value;
        EXPECT_NEAR(e->extra_gradient_norms[b].value, expected, 1e-4 * expected)
            << one.extra_gradient_norms[b].name;
        if (expected == 0.0) {
          EXPECT_EQ(e->extra_gradient_norms[b].value, 0.0);
        }
      }
    }
    EXPECT_LT(MaxRelative(g1, g2), 1e-4);
    EXPECT_LT(MaxRelative(g1, g3), 1e-4);
  }
};

TEST_F(NetObjectiveShardedTest, ShardsGiveTheOneTapeLossAndGradient) {
  ExpectShardsMatchOneTape(VariantConfig("baseline", "all"));
}

TEST_F(NetObjectiveShardedTest, ShardsGiveTheOneTapeLossWithLearnedTaskWeights) {
  nets::NetConfig config = VariantConfig("baseline", "all");
  config.task_weighting = nets::TaskWeighting::kUncertainty;
  ExpectShardsMatchOneTape(config);
}

TEST_F(NetObjectiveShardedTest, MoreShardsThanScenesLeavesSomeEmpty) {
  ObjectiveEvaluation one, four;
  std::vector<float> g1, g4;
  Evaluate(VariantConfig("baseline", "all"), 1, {3, 1}, &one, &g1);
  Evaluate(VariantConfig("baseline", "all"), 4, {3, 1}, &four, &g4);
  EXPECT_NEAR(four.total, one.total, 1e-5 * std::abs(one.total));
  EXPECT_LT(MaxRelative(g1, g4), 1e-4);
}

}  // namespace
}  // namespace ssli::solver
