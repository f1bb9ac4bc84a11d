// NetObjective (solver/net_objective.h) on the labeled real samples: its
// terms are the cost functors' values on the network outputs and its
// gradient is the functor-seeded backward pass (both computed by a second
// path, tests/solver/reference_losses.h), lambdas weight the pretext terms,
// the pretext-only gradient norms are reported, and it is deterministic.
#include "solver/net_objective.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "solver/gradient_norms.h"
#include "tests/solver/reference_losses.h"

namespace ssli::solver {
namespace {

using test::NetUnderTest;
using test::VariantConfig;

class NetObjectiveTest : public test::LabeledSamplesTest {};

std::vector<std::string> Names(const std::vector<ParameterBlockRange>& blocks) {
  std::vector<std::string> names;
  for (const ParameterBlockRange& b : blocks) names.push_back(b.name);
  return names;
}

TEST_F(NetObjectiveTest, TermsAndBlocksFollowTheVariant) {
  NetUnderTest baseline(VariantConfig("baseline", "none"), &cache_, 1);
  EXPECT_EQ(baseline.objective->TermNames(),
            (std::vector<std::string>{"trajectory_regression", "mode_confidence"}));
  EXPECT_EQ(Names(baseline.objective->ParameterBlocks()),
            (std::vector<std::string>{"actor_net", "map_net", "m2a", "a2a", "header"}));
  EXPECT_EQ(baseline.objective->NumSamples(), 5);
  EXPECT_EQ(baseline.objective->NumParameters(), baseline.net.layout().size());

  NetUnderTest no_a2a(VariantConfig("no_a2a", "ti,rg"), &cache_, 1);
  EXPECT_EQ(no_a2a.objective->TermNames(),
            (std::vector<std::string>{"trajectory_regression", "mode_confidence", "range_gap",
                                      "interaction_type"}));
  EXPECT_EQ(Names(no_a2a.objective->ParameterBlocks()),
            (std::vector<std::string>{"actor_net", "map_net", "m2a", "header", "pretext_rg",
                                      "pretext_ti"}));
}

TEST_F(NetObjectiveTest, TermsAreTheCostFunctorsOnTheNetworkOutputs) {
  NetUnderTest t(VariantConfig("baseline", "all"), &cache_, 3);
  // Scene 0 (2645) is non-interactive; 1, 2, 3 have 1, 3 and 2 interacting agents.
  const std::vector<int64_t> records = {2, 0, 3, 1};
  ObjectiveEvaluation ev;
  std::vector<float> gradient(t.objective->NumParameters());
  ASSERT_TRUE(t.objective->Evaluate(records, t.params.values(), &ev, gradient.data()));
  const std::vector<double> expected = test::FunctorTerms(t, cache_, records);
  ASSERT_EQ(ev.terms.size(), 6u);
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_GT(expected[i], 0.0) << t.objective->TermNames()[i];
    EXPECT_NEAR(ev.terms[i], expected[i], 2e-5 * std::max(1.0, expected[i]))
        << t.objective->TermNames()[i];
  }
  EXPECT_NEAR(ev.total, std::accumulate(expected.begin(), expected.end(), 0.0), 1e-4 * ev.total);
  EXPECT_GE(ev.times.data, 0.0);
  EXPECT_GT(ev.times.forward, 0.0);
  EXPECT_GT(ev.times.backward, 0.0);
}

TEST_F(NetObjectiveTest, LambdasWeightThePretextTerms) {
  const nets::NetConfig config = VariantConfig("baseline", "rg,dm");
  nets::SsliNet net(config);
  nets::Parameters<float> params(net.layout());
  params.Initialize(4);
  NetObjectiveOptions unit, weighted;
  unit.weights = weighted.weights = test::AllHeads(config);
  weighted.weights.lambda = {0.5, 1.0, 3.0, 1.0};
  NetObjective a(&net, &cache_, unit), b(&net, &cache_, weighted);
  const std::vector<int64_t> records = {1, 2, 3};
  ObjectiveEvaluation ea, eb;
  ASSERT_TRUE(a.Evaluate(records, params.values(), &ea, nullptr));
  ASSERT_TRUE(b.Evaluate(records, params.values(), &eb, nullptr));
  EXPECT_EQ(eb.terms[0], ea.terms[0]);
  EXPECT_EQ(eb.terms[1], ea.terms[1]);
  EXPECT_DOUBLE_EQ(eb.terms[2], 0.5 * ea.terms[2]);
  EXPECT_DOUBLE_EQ(eb.terms[3], 3.0 * ea.terms[3]);
  EXPECT_NEAR(eb.total, ea.terms[0] + ea.terms[1] + 0.5 * ea.terms[2] + 3.0 * ea.terms[3], 1e-9);
}

TEST_F(NetObjectiveTest, GradientMatchesTheFunctorSeededDoublePass) {
  const nets::NetConfig config = VariantConfig("baseline", "all");
  NetUnderTest t(config, &cache_, 5);
  NetObjectiveOptions options;
  options.weights = test::AllHeads(config);
  options.weights.lambda = {1.0, 0.5, 2.0, 1.5};
  NetObjective objective(&t.net, &cache_, options);
  const std::vector<int64_t> records = {4, 3, 2, 1, 0};
  std::vector<float> gradient(objective.NumParameters());
  ObjectiveEvaluation ev;
  ASSERT_TRUE(objective.Evaluate(records, t.params.values(), &ev, gradient.data()));
  const std::vector<double> reference =
      test::ReferenceGradient(t, cache_, records, options.weights.lambda);
  ASSERT_EQ(reference.size(), gradient.size());
  // Per block: float against double, relative to the block's largest entry.
  for (const ParameterBlockRange& b : objective.ParameterBlocks()) {
    double scale;
    const double error = test::BlockError(gradient, reference, b, &scale);
    if (b.name == "map_net") {  // map-free scenes: no lane node, no gradient
      EXPECT_EQ(scale, 0.0);
      EXPECT_EQ(error, 0.0);
      continue;
    }
    ASSERT_GT(scale, 0.0) << b.name;
    EXPECT_LT(error, 1e-3) << b.name << ": max entry " << scale;
  }
}

TEST_F(NetObjectiveTest, EvaluationIsDeterministic) {
  NetUnderTest t(VariantConfig("baseline", "all"), &cache_, 6);
  const int64_t n = t.objective->NumParameters();
  std::vector<float> g1(n), g2(n), other(n);
  ObjectiveEvaluation e1, e2, e3;
  ASSERT_TRUE(t.objective->Evaluate(std::vector<int64_t>{3, 1}, t.params.values(), &e1, g1.data()));
  ASSERT_TRUE(
      t.objective->Evaluate(std::vector<int64_t>{0, 2, 4}, t.params.values(), &e3, other.data()));
  ASSERT_TRUE(t.objective->Evaluate(std::vector<int64_t>{3, 1}, t.params.values(), &e2, g2.data()));
  EXPECT_EQ(e1.total, e2.total);
  EXPECT_EQ(e1.terms, e2.terms);
  EXPECT_EQ(g1, g2);
  EXPECT_NE(e1.total, e3.total);
  // Without a gradient the values are the same.
  ObjectiveEvaluation value_only;
  ASSERT_TRUE(
      t.objective->Evaluate(std::vector<int64_t>{3, 1}, t.params.values(), &value_only, nullptr));
  EXPECT_EQ(value_only.terms, e1.terms);
}

TEST_F(NetObjectiveTest, ReportsThePretextOnlyGradientPerBlock) {
  NetUnderTest t(VariantConfig("baseline", "all"), &cache_, 7);
  const int64_t n = t.objective->NumParameters();
  const std::vector<int64_t> records = {1, 2, 3};
  std::vector<float> full(n), pretext_only(n);
  ObjectiveEvaluation ev, pretext_ev;
  ASSERT_TRUE(t.objective->Evaluate(records, t.params.values(), &ev, full.data()));
  const std::vector<bool> pretext_terms = {false, false, true, true, true, true};
  ASSERT_TRUE(t.objective->EvaluateTerms(records, t.params.values(), pretext_terms, &pretext_ev,
                                         pretext_only.data()));
  const std::vector<ParameterBlockRange> blocks = t.objective->ParameterBlocks();
  ASSERT_EQ(ev.extra_gradient_norms.size(), blocks.size());
  for (size_t b = 0; b < blocks.size(); ++b) {
    EXPECT_EQ(ev.extra_gradient_norms[b].name, "pretext/" + blocks[b].name);
    EXPECT_DOUBLE_EQ(ev.extra_gradient_norms[b].value,
                     GradientNorm(pretext_only.data(), blocks[b].offset, blocks[b].size))
        << blocks[b].name;
    const bool reachable = blocks[b].name == "a2a" || blocks[b].name.rfind("pretext_", 0) == 0;
    if (reachable) {
      EXPECT_GT(ev.extra_gradient_norms[b].value, 0.0) << blocks[b].name;
    } else {
      EXPECT_EQ(ev.extra_gradient_norms[b].value, 0.0) << blocks[b].name;
    }
  }
}

TEST_F(NetObjectiveTest, ABatchWithoutInteractingPairsHasZeroPretextTerms) {
  NetUnderTest t(VariantConfig("baseline", "all"), &cache_, 8);
  ObjectiveEvaluation ev;
  std::vector<float> gradient(t.objective->NumParameters());
  ASSERT_TRUE(t.objective->Evaluate(std::vector<int64_t>{0}, t.params.values(), &ev,
                                    gradient.data()));  // 2645: non-interactive
  EXPECT_GT(ev.terms[0], 0.0);
  for (size_t i = 2; i < ev.terms.size(); ++i) EXPECT_EQ(ev.terms[i], 0.0);
  for (const NamedValue& v : ev.extra_gradient_norms) EXPECT_EQ(v.value, 0.0) << v.name;
}

}  // namespace
}  // namespace ssli::solver
