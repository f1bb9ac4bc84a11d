// LaneGCN layers: parameter counts from the layer definitions and
// finite-difference gradients with respect to inputs and parameters.
#include <cmath>

#include <gtest/gtest.h>

#include "nets/attention.h"
#include "nets/basic_layers.h"
#include "nets/header.h"
#include "nets/ops_rows.h"
#include "nets/pretext_head.h"
#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckLayerGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;
using P = Parameters<double>;

TEST(LayersTest, ParameterCountsFollowTheLayerDefinitions) {
  ParameterLayout layout;
  layout.AddBlock("b");
  // nn.Linear(2, 128): 2*128 + 128.
  EXPECT_EQ(LinearLayer(&layout, "l", 2, 128).num_parameters(), 384);
  // LaneGCN Linear(384, 128, GN): 384*128 + 2*128.
  EXPECT_EQ(LinearGn(&layout, "g", 384, 128).num_parameters(), 49408);
  // LinearRes(128, 128): 2*128*128 + 4*128; (129, 128) adds the transform 129*128 + 2*128.
  EXPECT_EQ(LinearRes(&layout, "r", 128, 128).num_parameters(), 33280);
  EXPECT_EQ(LinearRes(&layout, "t", 129, 128).num_parameters(), 50176);
  // Res1d(3, 32): 3*32*3 + 32*32*3 + 4*32 + downsample 3*32 + 2*32.
  EXPECT_EQ(Res1d(&layout, "a", 3, 32).num_parameters(), 3648);
  // Res1d(64, 128, stride 2): 64*128*3 + 128*128*3 + 4*128 + 64*128 + 2*128.
  EXPECT_EQ(Res1d(&layout, "c", 64, 128, 2).num_parameters(), 82688);
  EXPECT_EQ(Res1d(&layout, "d", 128, 128).num_parameters(), 98816);
  // Att(128, 128): dist 384 + 16640, query 16640, ctx 49408 + 16384, agt 16384, norm 256,
  // linear 16640.
  EXPECT_EQ(Attention(&layout, "att", 128, 128).num_parameters(), 132736);
}

TEST(LayersTest, LinearGnAndLinearResGradients) {
  ParameterLayout layout;
  layout.AddBlock("b");
  LinearGn gn(&layout, "gn", 5, 6, true);
  LinearRes same(&layout, "same", 6, 6);
  LinearRes projected(&layout, "proj", 5, 6);
  const auto x = RandomMatrix(4, 5, 1, -2, 2);
  EXPECT_TRUE(CheckLayerGradients(
      layout, [&](const P& p, Tape<double>*, In in) { return gn.Forward(p, in[0]); }, {x}));
  EXPECT_TRUE(CheckLayerGradients(
      layout,
      [&](const P& p, Tape<double>*, In in) { return same.Forward(p, gn.Forward(p, in[0])); },
      {x}));
  EXPECT_TRUE(CheckLayerGradients(
      layout, [&](const P& p, Tape<double>*, In in) { return projected.Forward(p, in[0]); }, {x}));
}

TEST(LayersTest, Res1dGradients) {
  ParameterLayout layout;
  layout.AddBlock("b");
  Res1d down(&layout, "down", 3, 4, 2);             // stride 2 with downsample
  Res1d keep(&layout, "keep", 4, 4, 1);             // identity residual
  Res1d widen(&layout, "widen", 3, 5, 1);           // 1x1 stride-1 projection
  const auto x = RandomMatrix(2 * 8, 3, 2, -2, 2);  // 2 sequences of 8 steps
  EXPECT_EQ(down.OutputSteps(8), 4);
  EXPECT_TRUE(CheckLayerGradients(layout,
                                  [&](const P& p, Tape<double>*, In in) {
                                    return keep.Forward(p, down.Forward(p, in[0], 8), 4);
                                  },
                                  {x}));
  EXPECT_TRUE(CheckLayerGradients(
      layout, [&](const P& p, Tape<double>*, In in) { return widen.Forward(p, in[0], 8); }, {x}));
}

// Two scenes: scene 0 has agents {0, 1} and context {0, 1, 2}; scene 1 has
// agent {2} and no context in range except one node; scene 2 (agent 3) has
// no context rows at all.
struct AttentionFixture {
  io::MatrixXfR agent_ctrs, context_ctrs;
  std::vector<int> agent_offsets = {0, 2, 3, 4};
  std::vector<int> context_offsets = {0, 3, 5, 5};
  AttentionFixture() {
    agent_ctrs.resize(4, 2);
    agent_ctrs << 0, 0, 3, 1, 50, 50, -20, 4;
    context_ctrs.resize(5, 2);
    context_ctrs << 1, 1, 2, -2, 30, 30, 51, 49, 90, 90;
  }
};

TEST(LayersTest, AttentionPairsStayInsideTheirScene) {
  AttentionFixture f;
  Tape<double> tape;
  AttentionPairs<double> pairs =
      BuildAttentionPairs(&tape, f.agent_ctrs, std::span<const int>(f.agent_offsets),
                          f.context_ctrs, std::span<const int>(f.context_offsets), 6.0);
  // Agent 0 reaches contexts 0 (1.41 m) and 1 (2.83 m); agent 1 reaches 0 (2 m) and 1 (3.16 m);
  // agent 2 reaches 3 (1.41 m) but not 4; agent 3's scene has no context.
  ASSERT_EQ(pairs.size, 5);
  const int32_t agents[5] = {0, 0, 1, 1, 2}, contexts[5] = {0, 1, 0, 1, 3};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(pairs.agent.index[i], agents[i]);
    EXPECT_EQ(pairs.context.index[i], contexts[i]);
  }
  EXPECT_EQ(pairs.used_context.size, 3);
  EXPECT_DOUBLE_EQ(pairs.offsets.value(1, 0), 0 - 2);
  EXPECT_DOUBLE_EQ(pairs.offsets.value(1, 1), 0 + 2);
}

TEST(LayersTest, AttentionGradientsWithPairlessAgents) {
  AttentionFixture f;
  ParameterLayout layout;
  layout.AddBlock("b");
  Attention att(&layout, "att", 4, 3);
  const auto agents = RandomMatrix(4, 4, 4, -2, 2), context = RandomMatrix(5, 3, 5, -2, 2);
  // 6 m: 3 of 5 context rows used (compact projection); 100 m: 4 of 5 (full); 0.5 m: no pairs.
  for (double distance : {6.0, 100.0, 0.5}) {
    EXPECT_TRUE(CheckLayerGradients(layout,
                                    [&](const P& p, Tape<double>* tape, In in) {
                                      AttentionPairs<double> pairs = BuildAttentionPairs(
                                          tape, f.agent_ctrs, std::span<const int>(f.agent_offsets),
                                          f.context_ctrs, std::span<const int>(f.context_offsets),
                                          distance);
                                      return att.Forward(p, in[0], in[1], pairs);
                                    },
                                    {agents, context}))
        << "distance " << distance;
  }
}

TEST(LayersTest, AttentionOutputOfAnAgentDependsOnlyOnItsPairs) {
  // Agent 3 has no pairs: its output is relu(GN(W_lin relu(GN(W_agt v))) + v), whatever the
  // other agents and contexts hold.
  AttentionFixture f;
  ParameterLayout layout;
  layout.AddBlock("b");
  Attention att(&layout, "att", 4, 3);
  Parameters<double> p(layout);
  test::RandomizeParameters(9, &p);
  auto run = [&](double scale) {
    Tape<double> tape;
    auto agents = RandomMatrix(4, 4, 4, -2, 2), context = RandomMatrix(5, 3, 5, -2, 2);
    for (int i = 0; i < 12; ++i) agents.values[i] *= scale;  // agents 0..2 only
    for (double& v : context.values) v *= scale;
    AttentionPairs<double> pairs =
        BuildAttentionPairs(&tape, f.agent_ctrs, std::span<const int>(f.agent_offsets),
                            f.context_ctrs, std::span<const int>(f.context_offsets), 6.0);
    Var<double> out = att.Forward(p, tape.Constant(4, 4, agents.values.data()),
                                  tape.Constant(5, 3, context.values.data()), pairs);
    return std::vector<double>(out.value() + 12, out.value() + 16);
  };
  const std::vector<double> a = run(1.0), b = run(-3.0);
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], 1e-13);
}

}  // namespace
}  // namespace ssli::nets

namespace ssli::nets {
namespace {

TEST(LayersTest, HeaderGradientsWithFixedEndpoints) {
  NetConfig config;
  config.actor_width = 5;
  config.num_modes = 3;
  config.future_steps = 4;
  ParameterLayout layout;
  layout.AddBlock("header");
  Header header(&layout, "header", config);
  const auto actors = RandomMatrix(4, 5, 31, -2, 2), ctrs = RandomMatrix(4, 2, 32, -5, 5),
             endpoints = RandomMatrix(12, 2, 33, -8, 8);
  EXPECT_TRUE(CheckLayerGradients(layout,
                                  [&](const P& p, Tape<double>* tape, In in) {
                                    HeaderOutputs<double> out = header.Forward(
                                        p, in[0], tape->Constant(4, 2, ctrs.values.data()),
                                        tape->Constant(12, 2, endpoints.values.data()));
                                    return ConcatColumns({out.reg, out.cls});
                                  },
                                  {actors}));
}

TEST(LayersTest, HeaderModesMatchSeparateBranches) {
  // Mode k of the grouped evaluation equals a LinearRes + Linear built from
  // mode k's slices of the stacked tensors, plus the actor centre.
  NetConfig config;
  config.actor_width = 4;
  config.num_modes = 2;
  config.future_steps = 3;
  ParameterLayout layout;
  layout.AddBlock("header");
  Header header(&layout, "header", config);
  Parameters<double> p(layout);
  test::RandomizeParameters(41, &p);
  const auto actors = RandomMatrix(3, 4, 42), ctrs = RandomMatrix(3, 2, 43, -5, 5);
  Tape<double> tape;
  HeaderOutputs<double> out = header.Forward(p, tape.Constant(3, 4, actors.values.data()),
                                             tape.Constant(3, 2, ctrs.values.data()));
  auto tensor = [&](const std::string& name) {
    const int i = layout.FindParameter(name);
    CHECK_GE(i, 0) << name;
    return p.values() + layout.parameters()[i].offset;
  };
  const double* w1 = tensor("header.pred.{k}.0.linear1.weight");
  const double* g1 = tensor("header.pred.{k}.0.norm1.weight");
  const double* b1 = tensor("header.pred.{k}.0.norm1.bias");
  const double* w2 = tensor("header.pred.{k}.0.linear2.weight");
  const double* g2 = tensor("header.pred.{k}.0.norm2.weight");
  const double* b2 = tensor("header.pred.{k}.0.norm2.bias");
  const double* wo = tensor("header.pred.{k}.1.weight");
  const double* bo = tensor("header.pred.{k}.1.bias");
  auto layer_norm = [](std::vector<double> v, const double* g, const double* b) {
    double mean = 0, var = 0;
    for (double x : v) mean += x / v.size();
    for (double x : v) var += (x - mean) * (x - mean) / v.size();
    for (size_t i = 0; i < v.size(); ++i)
      v[i] = (v[i] - mean) / std::sqrt(var + 1e-5) * g[i] + b[i];
    return v;
  };
  for (int a = 0; a < 3; ++a) {
    const double* x = actors.values.data() + a * 4;
    for (int k = 0; k < 2; ++k) {
      std::vector<double> h(4), h2(4);
      for (int o = 0; o < 4; ++o) {
        for (int i = 0; i < 4; ++i) h[o] += w1[(k * 4 + o) * 4 + i] * x[i];
      }
      h = layer_norm(h, g1 + 4 * k, b1 + 4 * k);
      for (double& v : h) v = std::max(v, 0.0);
      for (int o = 0; o < 4; ++o) {
        for (int i = 0; i < 4; ++i) h2[o] += w2[(k * 4 + o) * 4 + i] * h[i];
      }
      h2 = layer_norm(h2, g2 + 4 * k, b2 + 4 * k);
      for (int o = 0; o < 4; ++o) h2[o] = std::max(h2[o] + x[o], 0.0);
      for (int j = 0; j < 6; ++j) {
        double y = bo[k * 6 + j] + ctrs.values[a * 2 + j % 2];
        for (int i = 0; i < 4; ++i) y += wo[(k * 6 + j) * 4 + i] * h2[i];
        EXPECT_NEAR(out.reg.value(a, k * 6 + j), y, 1e-12) << "actor " << a << " mode " << k;
      }
    }
  }
}

TEST(LayersTest, PretextHeadGradients) {
  ParameterLayout layout;
  layout.AddBlock("pretext_cd");
  PretextHead head(&layout, "pretext_cd", 4, 6, 3, 4);
  // LinearRes(4 + 1, 6) with its transform, LinearRes(6, 6), Linear(6, 3 modes x 4).
  EXPECT_EQ(head.num_parameters(),
            (5 * 6 + 6 * 6 + 4 * 6 + 5 * 6 + 2 * 6) + (2 * 36 + 4 * 6) + (6 * 12 + 12));
  const auto features = RandomMatrix(5, 4, 51), distance = RandomMatrix(3, 1, 52, 0, 20);
  const std::vector<int32_t> target = {0, 0, 3}, other = {1, 2, 4};
  EXPECT_TRUE(CheckLayerGradients(
      layout,
      [&](const P& p, Tape<double>* tape, In in) {
        return head.Forward(p, in[0], MakeRowIndex(tape, target, 5), MakeRowIndex(tape, other, 5),
                            tape->Constant(3, 1, distance.values.data()));
      },
      {features}));
}

}  // namespace
}  // namespace ssli::nets
