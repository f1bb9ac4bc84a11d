// The training objective on scenes with lane graphs (the SUMO fixture and
// its vector maps), where MapNet and M2A take part: the gradient matches the
// functor-seeded double pass on every block, the pretext gradient stays
// confined to A2A and the heads while the main gradient reaches MapNet, and
// the no-A2A variants keep bit-identical backbones including MapNet and M2A.
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/adam_solver.h"
#include "tests/solver/reference_losses.h"

namespace ssli::solver {
namespace {

using test::NetUnderTest;
using test::VariantConfig;

class NetMapScenesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    nets::kernels::SetNumThreads(1);
    const std::string path = test::TestDir() + "/sumo.cache";
    test::WriteLabeledSumoCache(path, 4);
    std::string error;
    ASSERT_TRUE(cache_.Open(path, &error)) << error;
    io::CachedScene scene;
    ASSERT_TRUE(cache_.Read(0, &scene, &error)) << error;
    ASSERT_GT(scene.tensors.graph.num_nodes(), 0);
  }
  const std::vector<int64_t> records_ = {0, 1, 2, 3};
  io::DatasetCacheReader cache_;
};

bool AllZero(const std::vector<float>& v) {
  for (float x : v) {
    if (x != 0.0f) return false;
  }
  return true;
}

TEST_F(NetMapScenesTest, GradientMatchesTheFunctorSeededDoublePassOnEveryBlock) {
  const nets::NetConfig config = VariantConfig("baseline", "all");
  NetUnderTest t(config, &cache_, 41);
  std::vector<float> gradient(t.objective->NumParameters());
  ObjectiveEvaluation ev;
  ASSERT_TRUE(t.objective->Evaluate(records_, t.params.values(), &ev, gradient.data()));
  for (size_t i = 2; i < ev.terms.size(); ++i) {
    EXPECT_GT(ev.terms[i], 0.0) << t.objective->TermNames()[i];
  }
  const std::vector<double> reference =
      test::ReferenceGradient(t, cache_, records_, {1.0, 1.0, 1.0, 1.0});
  for (const ParameterBlockRange& b : t.objective->ParameterBlocks()) {
    double scale;
    const double error = test::BlockError(gradient, reference, b, &scale);
    ASSERT_GT(scale, 0.0) << b.name;
    EXPECT_LT(error, 1e-3) << b.name << ": max entry " << scale;
  }
}

TEST_F(NetMapScenesTest, PretextGradientIsConfinedWhileTheMainOneReachesTheMap) {
  NetUnderTest t(VariantConfig("baseline", "all"), &cache_, 42);
  const int64_t n = t.objective->NumParameters();
  std::vector<float> pretext(n), main(n);
  ObjectiveEvaluation ev;
  ASSERT_TRUE(t.objective->EvaluateTerms(
      records_, t.params.values(), {false, false, true, true, true, true}, &ev, pretext.data()));
  ASSERT_TRUE(t.objective->EvaluateTerms(
      records_, t.params.values(), {true, true, false, false, false, false}, &ev, main.data()));
  for (const ParameterBlockRange& b : t.objective->ParameterBlocks()) {
    const bool reachable = b.name == "a2a" || b.name.rfind("pretext_", 0) == 0;
    EXPECT_EQ(AllZero(t.Block(pretext, b.name)), !reachable) << b.name;
    EXPECT_EQ(AllZero(t.Block(main, b.name)), b.name.rfind("pretext_", 0) == 0) << b.name;
  }
}

TEST_F(NetMapScenesTest, NoA2aVariantsKeepBitIdenticalBackbones) {
  NetUnderTest plain(VariantConfig("no_a2a", "none"), &cache_, 43);
  NetUnderTest pretext(VariantConfig("no_a2a", "all"), &cache_, 43);
  AdamOptions options;
  options.batch_size = 2;
  options.max_epochs = 3;
  options.seed = 9;
  std::vector<float> a = plain.Values(), b = pretext.Values();
  AdamState sa, sb;
  TrainingSummary ma, mb;
  SolveAdam(options, plain.objective.get(), a.data(), &sa, &ma);
  SolveAdam(options, pretext.objective.get(), b.data(), &sb, &mb);
  ASSERT_EQ(ma.num_accepted, 6);
  ASSERT_EQ(mb.num_accepted, 6);
  EXPECT_NE(ma.records.back().loss, mb.records.back().loss);
  for (const char* block : {"actor_net", "map_net", "m2a", "header"}) {
    const std::vector<float> x = plain.Block(a, block), y = pretext.Block(b, block);
    ASSERT_EQ(x.size(), y.size());
    EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(float)), 0) << block;
    EXPECT_NE(x, plain.Block(plain.Values(), block)) << block << " was not trained";
  }
}

}  // namespace
}  // namespace ssli::solver
